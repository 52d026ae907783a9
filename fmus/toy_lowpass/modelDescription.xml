<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ToyLowPass" guid="{7d3412fe-a30e-fe62-f3b8-145a6c8cb3e2}" description="First-order low-pass filter (toy FMU of rijke-fmi-export)" author="rijke" version="0.1.0" generationTool="rijke-fmi-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="toy_lowpass" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Calling sequence and state changes"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logAll" description="Enables all categories"/>
    <Category name="logModel" description="Messages of the low-pass model"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.0" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="tau" valueReference="0" description="Time constant" causality="parameter" variability="tunable">
      <Real unit="s" min="1e-6" max="1000000.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="1" description="Input signal" causality="input" variability="continuous">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="2" description="Filtered output" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="y0" valueReference="3" description="Initial value of y" causality="parameter" variability="fixed">
      <Real unit="V" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="steps" valueReference="4" description="Number of completed steps" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="enabled" valueReference="5" description="Filter enabled" causality="parameter" variability="tunable">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="gain[1]" valueReference="6" description="Output gains" causality="parameter" variability="fixed">
      <Real min="-10.0" max="10.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="gain[2]" valueReference="7" description="Output gains" causality="parameter" variability="fixed">
      <Real min="-10.0" max="10.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="y_gain[1]" valueReference="8" description="Gained outputs" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="y_gain[2]" valueReference="9" description="Gained outputs" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="label" valueReference="10" description="Free-text label" causality="parameter" variability="fixed">
      <String start="lowpass"/>
    </ScalarVariable>
    <ScalarVariable name="max_step" valueReference="11" description="Steps longer than this are discarded (0: no limit)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="5"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
