<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Trivial"
  guid="@GUID@"
  description="Test-only model on the generic fmi2 layer: outputs = gain * inputs. Measures the layer's per-call cost; not a product FMU."
  author="velocity-friction-observer contributors"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="velocity-friction-observer fmi2-build (Trivial)"
  generationDateAndTime="2026-12-14T00:00:00Z"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Trivial"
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors and discarded steps: invalid calls, arguments or values, and steps the model could not complete"/>
    <Category name="logEvents" description="State-machine transitions and FMU state operations"/>
    <Category name="logCalls" description="Every call of the FMI API (verbose)"/>
    <Category name="logSteps" description="Each step's counter (the model's own category)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="u0" valueReference="1" causality="input" variability="continuous" description="Input 0, copied to y0">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u1" valueReference="2" causality="input" variability="continuous" description="Input 1, copied to y1">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u2" valueReference="3" causality="input" variability="continuous" description="Input 2, copied to y2">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u3" valueReference="4" causality="input" variability="continuous" description="Input 3, copied to y3">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y0" valueReference="100" causality="output" variability="continuous" description="Output 0: gain times input 0">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="y1" valueReference="101" causality="output" variability="continuous" description="Output 1: gain times input 1">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="y2" valueReference="102" causality="output" variability="continuous" description="Output 2: gain times input 2">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="y3" valueReference="103" causality="output" variability="continuous" description="Output 3: gain times input 3">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="gain" valueReference="200" causality="parameter" variability="tunable" description="Gain from each input to its output">
      <Real unit="1" start="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="steps" valueReference="300" causality="output" variability="discrete" description="Number of fmi2DoStep calls since initialization">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="400" causality="parameter" variability="fixed" description="Unused integer parameter, for the set/get paths">
      <Integer start="0" min="0" max="3"/>
    </ScalarVariable>
    <ScalarVariable name="enabled" valueReference="500" causality="parameter" variability="tunable" description="When false the outputs hold their values">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="label" valueReference="600" causality="parameter" variability="tunable" description="Free text, for the String paths">
      <String start="trivial"/>
    </ScalarVariable>
    <ScalarVariable name="stepLimit" valueReference="700" causality="parameter" variability="tunable" description="When above 0, the step after this many is discarded and the model asks to end the simulation (fmi2Terminated): a master's fmi2Discard path">
      <Integer start="0" min="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="10"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="10"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
