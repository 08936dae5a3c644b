<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="ScenarioDriver"
  guid="@GUID@"
  description="Plays a driving scenario (the bench's scenarios/*.toml, built in, or a scenario file) as time signals for the VehiclePlant: steering-wheel angle, road friction, set speed and brake command. Its outputs connect to the plant's inputs of the same names."
  author="velocity-friction-observer contributors"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="velocity-friction-observer fmi2-build (ScenarioDriver)"
  generationDateAndTime="2026-12-17T00:00:00Z"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="ScenarioDriver"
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
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors and discarded steps: invalid calls, arguments or values, and steps the model could not complete"/>
    <Category name="logEvents" description="State-machine transitions and FMU state operations"/>
    <Category name="logCalls" description="Every call of the FMI API (verbose)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="steeringWheelAngle" valueReference="100" causality="output" variability="continuous" description="Driver steering-wheel angle, positive steering left (0 where the scenario gives none)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="mu_road" valueReference="101" causality="output" variability="continuous" description="Road friction coefficient under all four wheels (0.85 where the scenario gives none, the plant's default)">
      <Real unit="1" min="0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="speedSetpoint" valueReference="102" causality="output" variability="continuous" description="Set speed of the plant's speed-holding driver (80 km/h where the scenario gives none, the plant's default)">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="brakeTorqueCommand" valueReference="103" causality="output" variability="continuous" description="Extra brake torque on each wheel (0 where the scenario gives none)">
      <Real unit="N.m" min="0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="mu_road_left" valueReference="104" causality="output" variability="continuous" description="Road friction under the left wheels of a split-mu road (-1 where the scenario gives none, the plant's default: mu_road applies)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="mu_road_right" valueReference="105" causality="output" variability="continuous" description="Road friction under the right wheels of a split-mu road (-1 where the scenario gives none, the plant's default: mu_road applies)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="scenarioNumber" valueReference="200" causality="parameter" variability="fixed" description="The built-in scenario to play: 1 = 5.1, 2 = 5.2, 3 = 5.3, 4 = 5.4, 5 = 5.5, 6 = brake-turn, 7 = low-speed, 8 = mu-step, 9 = sine, 10 = straight, 11 = abs-0.3, 12 = abs-0.85, 13 = abs-1.0, 14 = abs-mu-drop, 15 = gentle-brake, 16 = launch-0.3, 17 = split-mu-abs, 18 = abs-cycling, 19 = bank-turn, 20 = downhill-abs, 21 = pi-abs-0.3, 22 = pi-abs-0.85, 23 = pi-abs-1.0, 24 = pi-abs-mu-drop, 25 = bend-superelevated">
      <Integer start="4" min="1" max="25"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="scenarioFile" valueReference="201" causality="parameter" variability="fixed" description="The path (or file:// URI) of a scenario .toml file to play instead of the built-in one; empty: play scenarioNumber">
      <String start=""/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="mirror" valueReference="202" causality="parameter" variability="fixed" description="Play the scenario mirrored: the steering-wheel angle negated and the left and right road swapped, a right turn for a left one">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="scenarioDuration" valueReference="300" causality="calculatedParameter" variability="fixed" description="How long the scenario runs: the stop time it is meant for">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="scenarioOnset" valueReference="301" causality="calculatedParameter" variability="fixed" description="When the manoeuvre starts to excite the tires (or the road changes)">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="roadBank" valueReference="106" causality="output" variability="continuous" description="Road bank under the car, positive raising the left edge (0 where the scenario gives none: a flat road)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="roadGrade" valueReference="107" causality="output" variability="continuous" description="Road grade along the heading, positive climbing (0 where the scenario gives none)">
      <Real unit="rad"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
