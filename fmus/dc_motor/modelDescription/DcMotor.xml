<?xml version="1.0" encoding="UTF-8"?>
<!--
  The one source of truth for the variables of DcMotor.fmu (see src/companions/dc_motor.rs and
  docs/coupling.md). build.rs generates the Rust table and inserts guid and generationDateAndTime.
  Value references: 1-19 parameters, 20-29 inputs, 30-39 outputs.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="DcMotor"
  description="Separately excited (or permanent-magnet) DC motor: armature circuit L di/dt = V - R i - k w, rotor J dw/dt = k i - T_c - b w, flexible coupling to the driven shaft; armature voltage from an input or from a PI speed controller. Power-bond port: receives the shaft speed, returns the coupling torque."
  version="0.1.0"
  author="planetary_gearbox contributors"
  license="MIT OR Apache-2.0"
  generationTool="planetary_gearbox build.rs (quick-xml)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="DcMotor"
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
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
      <DisplayUnit name="Hz" factor="0.15915494309189535"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="H">
      <BaseUnit kg="1" m="2" s="-2" A="-2"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
    </Unit>
    <Unit name="V/rad">
      <BaseUnit kg="1" m="2" s="-3" A="-1" rad="-1"/>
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
    <ScalarVariable name="control_mode" valueReference="1" causality="parameter" variability="fixed" initial="exact"
      description="1: the armature voltage is the input voltage; 2: a PI speed controller sets the armature voltage from speed_setpoint and the rotor speed">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="armature_resistance" valueReference="2" causality="parameter" variability="fixed" initial="exact"
      description="Armature resistance R (assumed, datasheet-like for a 2.2 kW 180 V DC motor)">
      <Real unit="Ohm" min="1e-3" max="100" start="1.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="armature_inductance" valueReference="3" causality="parameter" variability="fixed" initial="exact"
      description="Armature inductance L (assumed: electrical time constant L/R = 10 ms, typical for this size)">
      <Real unit="H" min="1e-5" max="10" start="0.01"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="motor_constant" valueReference="4" causality="parameter" variability="fixed" initial="exact"
      description="Back-EMF constant k_e, equal to the torque constant k_t in N.m/A (assumed: (180 V - 1 Ohm * 14 A) / 188.5 rad/s at the 1800 rpm rating)">
      <Real unit="V.s/rad" min="1e-3" max="100" start="0.88"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="rotor_inertia" valueReference="5" causality="parameter" variability="fixed" initial="exact"
      description="Rotor inertia J (assumed, catalogue value for a 2.2 kW DC motor)">
      <Real unit="kg.m2" min="1e-6" max="100" start="0.012"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="viscous_friction" valueReference="6" causality="parameter" variability="fixed" initial="exact"
      description="Viscous bearing and windage friction b of the rotor (assumed: 0.4 N.m at 1800 rpm, 3 % of rated torque)">
      <Real unit="N.m.s/rad" min="0" max="10" start="0.002"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="coupling_stiffness" valueReference="7" causality="parameter" variability="fixed" initial="exact"
      description="Torsional stiffness of the flexible coupling from the rotor to the gearbox's drive end (assumed: a jaw coupling with an elastomer spider of this size)">
      <Real unit="N.m/rad" min="1" max="1e7" start="2000"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="coupling_damping" valueReference="8" causality="parameter" variability="fixed" initial="exact"
      description="Torsional damping of the coupling (assumed: about 5 % of critical damping of the coupling mode)">
      <Real unit="N.m.s/rad" min="0" max="1e4" start="0.3"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="speed_gain_p" valueReference="9" causality="parameter" variability="tunable" initial="exact"
      description="Proportional gain of the speed controller, V per rad/s (assumed: speed-loop crossover near 60 rad/s, below the armature pole R/L = 100 rad/s)">
      <Real unit="V.s/rad" min="0" max="1e4" start="1.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="speed_gain_i" valueReference="10" causality="parameter" variability="tunable" initial="exact"
      description="Integral gain of the speed controller, V per rad (assumed: the PI zero at 10 rad/s)">
      <Real unit="V/rad" min="0" max="1e6" start="10"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="supply_voltage" valueReference="11" causality="parameter" variability="fixed" initial="exact"
      description="Largest armature voltage magnitude the drive can apply; the controller saturates there and stops integrating (assumed: 220 V DC bus)">
      <Real unit="V" min="1" max="1e4" start="220"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="initial_speed" valueReference="12" causality="parameter" variability="fixed" initial="exact"
      description="Rotor speed at the start time">
      <Real unit="rad/s" min="-1000" max="1000" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="initial_torque" valueReference="13" causality="parameter" variability="fixed" initial="exact"
      description="Coupling torque at the start time (the rotor then starts in equilibrium: current and controller state follow)">
      <Real unit="N.m" min="-10000" max="10000" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="voltage" valueReference="20" causality="input" variability="continuous"
      description="Armature voltage (control_mode 1)">
      <Real unit="V" min="-10000" max="10000" start="0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="speed_setpoint" valueReference="21" causality="input" variability="continuous"
      description="Rotor speed the controller holds (control_mode 2); default 30 Hz, the paper's input speed">
      <Real unit="rad/s" min="-1000" max="1000" start="188.49555921538757"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="shaft_speed" valueReference="22" causality="input" variability="continuous"
      description="Speed of the driven shaft at the coupling (connect the gearbox's input_shaft_speed)">
      <Real unit="rad/s" min="-1000" max="1000" start="0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="shaft_torque" valueReference="30" causality="output" variability="continuous" initial="calculated"
      description="Torque the coupling applies to the driven shaft (connect to the gearbox's input_torque)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="rotor_speed" valueReference="31" causality="output" variability="continuous" initial="calculated"
      description="Rotor speed">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="armature_current" valueReference="32" causality="output" variability="continuous" initial="calculated"
      description="Armature current">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="armature_voltage" valueReference="33" causality="output" variability="continuous" initial="calculated"
      description="Armature voltage applied (the input or the controller's, after saturation)">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="electromagnetic_torque" valueReference="34" causality="output" variability="continuous" initial="calculated"
      description="Air-gap torque k_t * i">
      <Real unit="N.m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="17" dependencies="16"/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
