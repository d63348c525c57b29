<?xml version="1.0" encoding="UTF-8"?>
<!--
  The one source of truth for the variables of PlanetaryGearbox.fmu.
  build.rs reads this file, generates the Rust variable table from it, and inserts the
  attributes guid (derived from this file's content) and generationDateAndTime (from
  SOURCE_DATE_EPOCH) into the root element; the packager writes the result into the FMU.
  Value references: 1-9 parameters (9 is housing1_sensor_angle), 10-19 inputs, 20-29 and from 30 on outputs (38 is the
  parameter housing2_sensor_angle; 40-43 and 50-59 belong to the FMI 3.0 sample blocks below, so
  housing2_vibration_instantaneous is 44); new variables
  are appended at the end of ModelVariables, so the indices of the existing ones stay.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="PlanetaryGearbox"
  description="Two-stage planetary gearbox (3 planets, then 4) with a tooth-root crack on one stage-1 sun tooth: lumped translational-rotational model with time-varying mesh stiffness from the potential-energy method; outputs the carrier angular accelerations"
  version="0.1.0"
  author="planetary_gearbox contributors"
  license="MIT OR Apache-2.0"
  generationTool="planetary_gearbox build.rs (quick-xml)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="PlanetaryGearbox"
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
      <DisplayUnit name="%" factor="100"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
      <DisplayUnit name="Hz" factor="0.15915494309189535"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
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
  <DefaultExperiment startTime="0" stopTime="1.1" tolerance="1e-6" stepSize="9.765625e-05"/>
  <VendorAnnotations>
    <!--
      FMI 3.0 only: fmi2_build::fmi3 makes PlanetaryGearbox-fmi3.fmu's model description from this
      file and adds these variables (docs/fmi.md, "FMI 3.0"); FMI 2.0 importers skip the
      annotation. Each Block is an array output holding every sample of the last communication
      step of the scalar output it names, at output_sample_rate, dimensioned by sample_capacity.
      Defaults: 10240 Hz, the sampling rate of the paper's test rig (spec gearbox.md) and of the
      FMI 2.0 FMU's DefaultExperiment step; 1024 samples, a step of up to 0.1 s at 10240 Hz (ten
      times the 1/100 s of a mechanical co-simulation).
    -->
    <Tool name="fmi2_build">
      <SampleBlocks>
        <Rate name="output_sample_rate" valueReference="40" start="10240" min="0" max="1048576"
          description="Sampling rate of the sample blocks, Hz (structural parameter): the model steps at 1/output_sample_rate inside each communication step, and each block holds the anti-aliased samples of the step; 0: no blocks, the model steps by the communication step as the FMI 2.0 FMU does"/>
        <Capacity name="sample_capacity" valueReference="41" start="1024" min="1" max="1048576"
          description="Length of each sample-block array (structural parameter): the most samples one communication step may hold"/>
        <Count name="sample_count" valueReference="42"
          description="Samples of the last communication step in each block (the first sample_count entries of each array)"/>
        <LastTime name="last_sample_time" valueReference="43"
          description="Time of the last sample of the blocks, s: sample i of n is at last_sample_time - (n - 1 - i) / output_sample_rate"/>
        <Block name="carrier1_angular_acceleration_samples" valueReference="50" of="carrier1_angular_acceleration"/>
        <Block name="carrier2_angular_acceleration_samples" valueReference="51" of="carrier2_angular_acceleration"/>
        <Block name="housing1_vibration_samples" valueReference="52" of="housing1_vibration"/>
        <Block name="input_shaft_angle_samples" valueReference="53" of="input_shaft_angle"/>
        <Block name="carrier1_angle_samples" valueReference="54" of="carrier1_angle"/>
        <Block name="carrier2_angle_samples" valueReference="55" of="carrier2_angle"/>
        <Block name="housing2_vibration_samples" valueReference="56" of="housing2_vibration"/>
      </SampleBlocks>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="crack_depth" valueReference="1" causality="parameter" variability="tunable" initial="exact"
      description="Crack depth at its deepest point as a fraction of the maximal crack depth (the crack path reaching the tooth centreline)">
      <Real unit="1" displayUnit="%" min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="crack_width" valueReference="2" causality="parameter" variability="tunable" initial="exact"
      description="Crack extent across the face width from one face (ignored when crack_through); the paper gearbox has a 10 mm face width">
      <Real unit="m" displayUnit="mm" min="0" max="0.01" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="crack_through" valueReference="3" causality="parameter" variability="tunable" initial="exact"
      description="Crack through the whole face width (crack_width is then ignored)">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="flexible_bodies" valueReference="4" causality="parameter" variability="fixed" initial="exact"
      description="Stage-1 sun and carrier elastic (the paper's rigid-flexible coupled model); false: all bodies rigid, the tooth pairs still compliant, so a crack still softens its pair">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="drive_mode" valueReference="5" causality="parameter" variability="fixed" initial="exact"
      description="1: the input shaft follows input_speed (stiff coupling); 2: the input rotor is driven by input_torque">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="gearbox_file" valueReference="6" causality="parameter" variability="fixed" initial="exact"
      description="Gearbox description (TOML): a path or a file:// URI; empty: the built-in paper gearbox shipped as resources/gearbox.toml">
      <String start=""/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="input_speed" valueReference="10" causality="input" variability="continuous"
      description="Speed the drive end of the input shaft follows (drive_mode 1); default 30 Hz, the paper's input speed. Unused in drive_mode 2 (the start speed there is initial_input_speed)">
      <Real unit="rad/s" displayUnit="rpm" min="-1000" max="1000" start="188.49555921538757"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="input_torque" valueReference="11" causality="input" variability="continuous"
      description="Torque on the drive rotor (drive_mode 2; ignored in drive_mode 1, with a warning): the drive's coupling torque, positive along positive rotation">
      <Real unit="N.m" min="-10000" max="10000" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="load_torque" valueReference="12" causality="input" variability="continuous"
      description="The load's torque on the load rotor, positive against positive rotation; load_convention 1 (brake): applied against the rotation whatever its direction, -T tanh(w / 0.1 rad/s); 2 (signed): applied as -T, so a negative value drives the shaft (an overrunning load). Start: assumed, as in docs/study.md: 10 N.m on the stage-1 sun times the overall ratio 30 Hz / 1.09375 Hz. Range: what the default gearbox carries; from about 1190 N.m its stage-2 meshes deflect past the 0.1 mm plausibility limit of the divergence check (docs/robustness.md, issue 14)">
      <Real unit="N.m" min="-1000" max="1000" start="274.2857142857143"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="carrier1_angular_acceleration" valueReference="20" causality="output" variability="continuous" initial="calculated"
      description="Angular acceleration of the stage-1 carrier (the paper's simulated signal) through the FMU's anti-alias low-pass, designed for the communication step h and run on the internal steps: linear phase, passband to 0.4/h (ripple under 0.1 dB), at least 80 dB down from 0.5/h, so its samples are alias-free at any step. It lags by antialias_delay (27 h at 1/10240 s; docs/sensors.md); the point value is carrier1_angular_acceleration_instantaneous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="carrier2_angular_acceleration" valueReference="21" causality="output" variability="continuous" initial="calculated"
      description="Angular acceleration of the stage-2 carrier (the output) through the same anti-alias low-pass as carrier1_angular_acceleration (lag antialias_delay)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="input_shaft_speed" valueReference="22" causality="output" variability="continuous" initial="calculated"
      description="Speed of the drive rotor at the drive end of the input shaft (in drive_mode 2 the speed to feed back to the driving motor's coupling)">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="output_shaft_speed" valueReference="23" causality="output" variability="continuous" initial="calculated"
      description="Speed of the load rotor at the load end of the output shaft (the speed to feed to the load model)">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="input_shaft_torque" valueReference="24" causality="output" variability="continuous" initial="calculated"
      description="Torque transmitted by the input shaft (its twist times its stiffness)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="output_shaft_torque" valueReference="25" causality="output" variability="continuous" initial="calculated"
      description="Torque transmitted by the output shaft (its twist times its stiffness)">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="sun1_planet1_mesh_stiffness" valueReference="26" causality="output" variability="continuous" initial="calculated"
      description="Current mesh stiffness between the stage-1 sun and planet 1 (the planet that meets the cracked tooth first)">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="sun1_planet1_mesh_force" valueReference="27" causality="output" variability="continuous" initial="calculated"
      description="Current mesh force between the stage-1 sun and planet 1">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="carrier1_mean_angular_acceleration" valueReference="28" causality="output" variability="continuous" initial="calculated"
      description="Mean angular acceleration of the stage-1 carrier over the last step (speed change / step): the paper's signal box-filtered over the step, so its samples alias far less than carrier1_angular_acceleration's">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="carrier2_mean_angular_acceleration" valueReference="29" causality="output" variability="continuous" initial="calculated"
      description="Mean angular acceleration of the stage-2 carrier over the last step (speed change / step)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="load_convention" valueReference="7" causality="parameter" variability="fixed" initial="exact"
      description="How load_torque acts: 1, a brake (against the rotation whatever its direction, smoothed over 0.1 rad/s; the rig's magnetic brake, the default); 2, signed (a load model that computes its torque from output_shaft_speed: fans, generators, overrunning loads)">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="initial_input_speed" valueReference="8" causality="parameter" variability="fixed" initial="exact"
      description="Speed of the drive rotor at the start in drive_mode 2, the whole train turning at its kinematic speeds (0: from rest, as a motor starting the rig); drive_mode 1 starts at input_speed">
      <Real unit="rad/s" displayUnit="rpm" min="-1000" max="1000" start="0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="input_torque_slope" valueReference="13" causality="input" variability="continuous"
      description="d(input_torque)/d(input_shaft_speed) of the driving model, N.m.s/rad (0: the torque is held over the step). Within a step the drive torque is input_torque + slope (w - w0), w0 the speed at the step's start: the drive is integrated implicitly, which keeps the coupling stable with stiff drives (docs/coupling.md)">
      <Real unit="N.m.s/rad" min="-1000000" max="0" start="0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="load_torque_slope" valueReference="14" causality="input" variability="continuous"
      description="d(load_torque)/d(output_shaft_speed) of the load model, N.m.s/rad (0: the torque is held over the step; a fan T = k w^2 gives 2 k w). Within a step the load torque is load_torque + slope (w - w0), w0 the speed at the step's start: the load is integrated implicitly, which keeps the coupling stable with stiff loads at any communication step (docs/coupling.md)">
      <Real unit="N.m.s/rad" min="0" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="carrier1_angular_acceleration_instantaneous" valueReference="30" causality="output" variability="continuous" initial="calculated"
      description="Angular acceleration of the stage-1 carrier at the end of the step, a point sample of the model's whole band (up to its highest natural frequency, 20-40 kHz): aliased when sampled at the step rate">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="carrier2_angular_acceleration_instantaneous" valueReference="31" causality="output" variability="continuous" initial="calculated"
      description="Angular acceleration of the stage-2 carrier at the end of the step, a point sample (aliased at the step rate)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="antialias_delay" valueReference="32" causality="output" variability="continuous" initial="calculated"
      description="Group delay of the anti-alias low-pass of the filtered outputs, s (constant over frequency: linear phase): a filtered value reported at time t is the band-limited signal at t - antialias_delay. a whole number of communication steps, 26 to 29 (27 at 1/10240 s; a fraction of a step more for steps above 1024 internal steps); 0 before the first step">
      <Real unit="s" displayUnit="ms"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="input_shaft_angle" valueReference="33" causality="output" variability="continuous" initial="calculated"
      description="Tachometer: angle of the drive end of the input shaft (the coordinate of input_shaft_speed), wrapped to [0, 2 pi); it passes 0 once per revolution. A point value at the end of the step, at the same instant as carrier1_angular_acceleration_instantaneous (the filtered accelerations lag it by antialias_delay)">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="carrier1_angle" valueReference="34" causality="output" variability="continuous" initial="calculated"
      description="Tachometer: angle of the stage-1 carrier, wrapped to [0, 2 pi); planet 1 sits at this angle (docs/sensors.md)">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="carrier2_angle" valueReference="35" causality="output" variability="continuous" initial="calculated"
      description="Tachometer: angle of the stage-2 carrier (the output), wrapped to [0, 2 pi)">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="housing1_sensor_angle" valueReference="9" causality="parameter" variability="fixed" initial="exact"
      description="Angular position of the housing sensor on the stage-1 ring, from the axis the planet angles are measured from (planet 1 sits at carrier1_angle), rad, within a turn either way (the window is periodic)">
      <Real unit="rad" displayUnit="deg" min="-6.3" max="6.3" start="0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="housing1_vibration" valueReference="36" causality="output" variability="continuous" initial="calculated"
      description="Housing sensor on the stage-1 ring at housing1_sensor_angle: the ring-planet mesh forces, each weighted by the planet-pass window (1 + cos(angle of the planet from the sensor)) / 2 (McFadden and Smith 1985; docs/sensors.md), N: proportional to the housing acceleration at the sensor. Through the same anti-alias low-pass as carrier1_angular_acceleration (lag antialias_delay)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="housing1_vibration_instantaneous" valueReference="37" causality="output" variability="continuous" initial="calculated"
      description="housing1_vibration at the end of the step, a point value (aliased at the step rate)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="housing2_sensor_angle" valueReference="38" causality="parameter" variability="fixed" initial="exact"
      description="Angular position of the housing sensor on the stage-2 ring, from the axis the planet angles are measured from (stage-2 planet 1 sits at carrier2_angle), rad, within a turn either way (the window is periodic)">
      <Real unit="rad" displayUnit="deg" min="-6.3" max="6.3" start="0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="housing2_vibration" valueReference="39" causality="output" variability="continuous" initial="calculated"
      description="Housing sensor on the stage-2 ring at housing2_sensor_angle: the stage-2 ring-planet mesh forces, each weighted by the planet-pass window (1 + cos(angle of the planet from the sensor)) / 2 (McFadden and Smith 1985; docs/sensors.md), N. Through the same anti-alias low-pass as carrier2_angular_acceleration (lag antialias_delay)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="housing2_vibration_instantaneous" valueReference="44" causality="output" variability="continuous" initial="calculated"
      description="housing2_vibration at the end of the step, a point value (aliased at the step rate)">
      <Real unit="N"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <!-- Outputs come from the state at the end of each step: no direct feedthrough. -->
    <Outputs>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
    </Outputs>
    <!-- At initialization the outputs follow from the initial state, which the inputs and the
         crack set (rigid rotation at input_speed, static mesh stiffness at the crack). -->
    <InitialUnknowns>
      <Unknown index="10" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23 30"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23 30"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23 33"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 20 21 22 23 33"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
