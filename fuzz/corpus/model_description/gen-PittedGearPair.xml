<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PittedGearPair" guid="{2c9ae42c-c2a2-fb89-1c6e-057bf8d8ec3a}" description="18/47 spur gear pair whose driving pinion has one pitted tooth: time-varying mesh stiffness by the potential energy method, 4-DOF (2 torsional + 2 translational) dynamics, torques in, angles, speeds and vibration out" author="PittedGearPair contributors" version="0.1.0" generationTool="fmu-build 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="PittedGearPair" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, termination, resets and FMU-state calls"/>
    <Category name="logStatusWarning" description="Warnings and discarded steps"/>
    <Category name="logStatusError" description="Errors (always logged, whatever the logging setting)"/>
    <Category name="logStatusFatal" description="Fatal errors, e.g. internal panics (always logged)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="1.953125e-5"/>
  <ModelVariables>
    <ScalarVariable name="pinion.tau" valueReference="0" description="Accelerating torque on the pinion shaft (= -flange.tau, MSL convention)" causality="input" variability="continuous">
      <Real unit="N.m" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="gear.tau" valueReference="1" description="Accelerating torque on the gear shaft (a load is negative; start balances pinion.tau)" causality="input" variability="continuous">
      <Real unit="N.m" start="-52.22222222222222"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.phi" valueReference="2" description="Pinion angle (0 when pitted tooth 0 enters contact; unbounded)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.w" valueReference="3" description="Pinion speed" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <ScalarVariable name="gear.phi" valueReference="4" description="Gear angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="gear.w" valueReference="5" description="Gear speed" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.y" valueReference="6" description="Pinion displacement on its bearing along the line of action" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.v_y" valueReference="7" description="Pinion velocity along the line of action" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.a_y" valueReference="8" description="Pinion acceleration along the line of action (point value)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.a_y" valueReference="9" description="Accelerometer signal: pinion.a_y behind the anti-aliasing Butterworth low-pass" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="gear.y" valueReference="10" description="Gear displacement along the line of action" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="gear.v_y" valueReference="11" description="Gear velocity along the line of action" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="gear.a_y" valueReference="12" description="Gear acceleration along the line of action" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="mesh.force" valueReference="13" description="Mesh force k*dte + c*d(dte)/dt (0 when the teeth separate)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="mesh.stiffness" valueReference="14" description="Time-varying mesh stiffness k(pinion.phi) from the potential energy method" causality="output" variability="continuous">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="mesh.dte" valueReference="15" description="Dynamic transmission error along the line of action" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="mesh.pairs_in_contact" valueReference="16" description="Tooth pairs in contact" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="pinion.teeth" valueReference="17" description="Teeth of the driving, pitted pinion z1 (reconstructed default, see documentation)" causality="parameter" variability="fixed">
      <Integer min="1" start="18"/>
    </ScalarVariable>
    <ScalarVariable name="gear.teeth" valueReference="18" description="Teeth of the driven gear z2 (reconstructed default, see documentation)" causality="parameter" variability="fixed">
      <Integer min="1" start="47"/>
    </ScalarVariable>
    <ScalarVariable name="module" valueReference="19" description="Module m (reconstructed default, see documentation)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.0035"/>
    </ScalarVariable>
    <ScalarVariable name="pressure_angle" valueReference="20" description="Pressure angle alpha0 (reconstructed default, see documentation)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="0" max="1.5707963267948966" start="0.3490658503988659"/>
    </ScalarVariable>
    <ScalarVariable name="addendum_coefficient" valueReference="21" description="Addendum coefficient ha* (tip radius r + ha*·m) (reconstructed default, see documentation)" causality="parameter" variability="fixed">
      <Real min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="clearance_coefficient" valueReference="22" description="Clearance coefficient c* of the rack: cutter tip radius c*/(1 - sin alpha0)·m; root radius r - (ha* + c*)·m where no dedendum_coefficient is given (reconstructed default, see documentation)" causality="parameter" variability="fixed">
      <Real min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="face_width" valueReference="23" description="Face width L (reconstructed default, see documentation)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="youngs_modulus" valueReference="24" description="Young's modulus E of both gears (reconstructed default, see documentation)" causality="parameter" variability="fixed">
      <Real unit="Pa" min="0" start="206000000000"/>
    </ScalarVariable>
    <ScalarVariable name="poisson_ratio" valueReference="25" description="Poisson's ratio nu of both gears (reconstructed default, see documentation)" causality="parameter" variability="fixed">
      <Real min="0" max="0.5" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="density" valueReference="26" description="Density of both bodies (enters masses and inertias that are not set) (reconstructed default, see documentation)" causality="parameter" variability="fixed">
      <Real unit="kg/m3" min="0" start="7850"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.bore_radius" valueReference="27" description="Pinion hub bore radius (fillet-foundation term, derived inertia) (reconstructed default, see documentation)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.015"/>
    </ScalarVariable>
    <ScalarVariable name="gear.bore_radius" valueReference="28" description="Gear hub bore radius (fillet-foundation term, derived inertia) (reconstructed default, see documentation)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.025"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.mass" valueReference="29" description="Pinion mass m1; until set, the steel annulus between pitch and bore radius of the current geometry" causality="parameter" variability="fixed">
      <Real unit="kg" min="0" start="0.37843075326428277"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.inertia" valueReference="30" description="Pinion polar moment of inertia I1; until set, derived like pinion.mass" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="0.00023032241720547412"/>
    </ScalarVariable>
    <ScalarVariable name="gear.mass" valueReference="31" description="Gear mass m2; until set, derived like pinion.mass" causality="parameter" variability="fixed">
      <Real unit="kg" min="0" start="3.028463313085402"/>
    </ScalarVariable>
    <ScalarVariable name="gear.inertia" valueReference="32" description="Gear polar moment of inertia I2; until set, derived like pinion.mass" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="0.011190266581329095"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.bearing_stiffness" valueReference="33" description="Pinion bearing stiffness along the line of action (Meng et al. 2020)" causality="parameter" variability="fixed">
      <Real unit="N/m" min="0" start="656000000"/>
    </ScalarVariable>
    <ScalarVariable name="gear.bearing_stiffness" valueReference="34" description="Gear bearing stiffness along the line of action (Meng et al. 2020)" causality="parameter" variability="fixed">
      <Real unit="N/m" min="0" start="656000000"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.bearing_damping" valueReference="35" description="Pinion bearing damping (Meng et al. 2020)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="1800"/>
    </ScalarVariable>
    <ScalarVariable name="gear.bearing_damping" valueReference="36" description="Gear bearing damping (Meng et al. 2020)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="1800"/>
    </ScalarVariable>
    <ScalarVariable name="mesh.damping_ratio" valueReference="37" description="Mesh damping ratio zeta: c_m = 2 zeta sqrt(mean healthy k * m_e); may change between steps" causality="parameter" variability="tunable">
      <Real min="0" start="0.07"/>
    </ScalarVariable>
    <ScalarVariable name="pitting.level" valueReference="38" description="Preset pit layout: 0 = healthy (no pits), 1 = slight (4 pits in layer 1), 2 = moderate (8 pits in layer 1, 4 in layer 2), 3 = severe (8 pits in layer 1, 8 in layer 2); ignored when pitting.custom is not blank" causality="parameter" variability="fixed">
      <Integer min="0" max="3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="pitting.u" valueReference="39" description="Preset pits: centre height u of layer 1, along the tooth centre line from the base circle" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.0019"/>
    </ScalarVariable>
    <ScalarVariable name="pitting.a" valueReference="40" description="Preset pits: semi-axis a across the face width" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.0003"/>
    </ScalarVariable>
    <ScalarVariable name="pitting.b" valueReference="41" description="Preset pits: semi-axis b along the tooth height (layer 2 at u + 2b)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.0002"/>
    </ScalarVariable>
    <ScalarVariable name="pitting.depth" valueReference="42" description="Preset pits: depth" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0.0004"/>
    </ScalarVariable>
    <ScalarVariable name="pitting.custom" valueReference="43" description="Custom pit list overriding the preset: 'u,z,a,b,depth; ...' in mm (z across the face)" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="pinion.phi_start" valueReference="44" description="Pinion angle at the start time" causality="parameter" variability="fixed">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.w_start" valueReference="45" description="Pinion speed at the start time (gear speed follows from the ratio)" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="rpm" start="188.49555921538757"/>
    </ScalarVariable>
    <ScalarVariable name="solver.max_step" valueReference="46" description="Internal step grid: Taylor series steps of order 12, split exactly at tooth entry/exit and pit edges" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="1.953125e-5"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.cutoff" valueReference="47" description="Accelerometer anti-aliasing Butterworth low-pass: -3 dB frequency" causality="parameter" variability="fixed">
      <Real unit="Hz" min="0" start="8000"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.order" valueReference="48" description="Accelerometer low-pass order (even, 2 to 8)" causality="parameter" variability="fixed">
      <Integer min="2" max="8" start="8"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.profile_shift" valueReference="49" description="Profile shift coefficient x1 of the pinion (root radius r - (h_fP1* - x1)·m)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gear.profile_shift" valueReference="50" description="Profile shift coefficient x2 of the gear (root radius r - (h_fP2* - x2)·m)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.tip_alteration" valueReference="51" description="Tip alteration coefficient k1 of the pinion: tip radius r + (ha* + x1 + k1)·m (negative shortens the tip)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gear.tip_alteration" valueReference="52" description="Tip alteration coefficient k2 of the gear: tip radius r + (ha* + x2 + k2)·m (negative shortens the tip)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="centre_distance" valueReference="53" description="Operating centre distance a_w; 0 = the zero-backlash distance of the profile shifts (standard m(z1+z2)/2 without shift)" causality="parameter" variability="fixed">
      <Real unit="m" displayUnit="mm" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="pinion.dedendum_coefficient" valueReference="54" description="Dedendum coefficient h_fP1* of the basic rack profile that cut the pinion (the cutter's addendum): root radius r - (h_fP1* - x1)·m; 0 = addendum_coefficient + clearance_coefficient" causality="parameter" variability="fixed">
      <Real min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gear.dedendum_coefficient" valueReference="55" description="Dedendum coefficient h_fP2* of the basic rack profile that cut the gear (the cutter's addendum): root radius r - (h_fP2* - x2)·m; 0 = addendum_coefficient + clearance_coefficient" causality="parameter" variability="fixed">
      <Real min="0" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="45"/>
      <Unknown index="4" dependencies="46"/>
      <Unknown index="5" dependencies="1 2 18 19 20 21 22 23 24 25 26 27 28 29 31 33 34 35 39 40 41 42 43 44 45 50 51 52 53 54 55 56"/>
      <Unknown index="6" dependencies="18 19 46"/>
      <Unknown index="7" dependencies="1 2 18 19 20 21 24 27 28 29 31 33 34"/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies="1 2 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 38 39 40 41 42 43 44 45 46 50 51 52 53 54 55 56"/>
      <Unknown index="10" dependencies="1 2 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 38 39 40 41 42 43 44 45 46 48 49 50 51 52 53 54 55 56"/>
      <Unknown index="11" dependencies="1 2 18 19 20 21 24 27 28 29 31 33 35"/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies="1 2 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 38 39 40 41 42 43 44 45 46 50 51 52 53 54 55 56"/>
      <Unknown index="14" dependencies="1 2 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 38 39 40 41 42 43 44 45 46 50 51 52 53 54 55 56"/>
      <Unknown index="15" dependencies="18 19 20 21 22 23 24 25 26 28 29 39 40 41 42 43 44 45 50 51 52 53 54 55 56"/>
      <Unknown index="16" dependencies="1 2 18 19 20 21 22 23 24 25 26 27 28 29 31 33 34 35 39 40 41 42 43 44 45 50 51 52 53 54 55 56"/>
      <Unknown index="17" dependencies="18 19 20 21 22 45 50 51 52 53 54"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
