<?xml version="1.0" encoding="UTF-8"?>
<!--
  The one source of truth for the variables of MagneticBrake.fmu (see src/companions/magnetic_brake.rs
  and docs/coupling.md). build.rs generates the Rust table and inserts guid and generationDateAndTime.
  Value references: 1-9 parameters, 10-19 inputs, 20-29 outputs.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="MagneticBrake"
  description="Eddy-current (magnetic) brake: torque from the shaft speed and a command, after Wouterse (1991), or a constant torque. No state. Power-bond port: receives the shaft speed, returns the braking torque."
  version="0.1.0"
  author="planetary_gearbox contributors"
  license="MIT OR Apache-2.0"
  generationTool="planetary_gearbox build.rs (quick-xml)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="MagneticBrake"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
      <DisplayUnit name="Hz" factor="0.15915494309189535"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, parameter changes, state save and restore"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error: bad arguments, illegal call sequence, diverged integration"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="9.765625e-05"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="characteristic" valueReference="1" causality="parameter" variability="fixed" initial="exact"
      description="1: eddy-current brake, T = command * critical_torque * 2 (w/w_c) / (1 + (w/w_c)^2) (Wouterse 1991); 2: constant torque command * critical_torque, smoothed through zero speed">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="critical_torque" valueReference="2" causality="parameter" variability="fixed" initial="exact"
      description="Largest torque of the eddy-current characteristic at full command, reached at critical_speed; the full-command torque in characteristic 2 (assumed: the default 274 N.m load at about 0.9 command)">
      <Real unit="N.m" min="0" max="100000" start="500"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="critical_speed" valueReference="3" causality="parameter" variability="fixed" initial="exact"
      description="Speed of the largest eddy-current torque w_c (assumed: about 190 rpm, a disc brake of this size)">
      <Real unit="rad/s" min="0.001" max="10000" start="20"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="smoothing_speed" valueReference="4" causality="parameter" variability="fixed" initial="exact"
      description="Characteristic 2: the torque follows tanh(|w| / smoothing_speed), so it vanishes at rest instead of jumping (the same smoothing as the gearbox's brake input)">
      <Real unit="rad/s" min="1e-6" max="100" start="0.01"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="command" valueReference="10" causality="input" variability="continuous"
      description="Brake command, the fraction of the full excitation's torque (torque scales with the square of the coil current: this is that square, normalised)">
      <Real unit="1" min="0" max="1" start="1"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="shaft_speed" valueReference="11" causality="input" variability="continuous"
      description="Speed of the braked shaft (connect the gearbox's output_shaft_speed)">
      <Real unit="rad/s" min="-1000" max="1000" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="brake_torque" valueReference="20" causality="output" variability="continuous" initial="calculated"
      description="Magnitude of the torque opposing the rotation, never negative (connect to the gearbox's load_torque, which applies it against the rotation)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="brake_power" valueReference="21" causality="output" variability="continuous" initial="calculated"
      description="Power the brake dissipates, brake_torque * |shaft_speed|">
      <Real unit="W"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="5 6"/>
      <Unknown index="8" dependencies="5 6"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7" dependencies="1 2 3 4 5 6"/>
      <Unknown index="8" dependencies="1 2 3 4 5 6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
