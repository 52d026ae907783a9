<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ToyLowPass" instantiationToken="{67568571-3218-791d-be07-a6599cbe6461}" description="First-order low-pass filter (toy FMU of rijke-fmi-export)" author="rijke" version="0.1.0" generationTool="rijke-fmi-export 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="toy_lowpass" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" canHandleVariableCommunicationStepSize="true"/>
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
    <Category name="logStatusWarning" description="Messages with status fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi3Discard"/>
    <Category name="logStatusError" description="Messages with status fmi3Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi3Fatal"/>
    <Category name="logAll" description="Enables all categories"/>
    <Category name="logModel" description="Messages of the low-pass model"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.0" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="tau" valueReference="1" description="Time constant" causality="parameter" variability="tunable" unit="s" min="1e-6" max="1000000.0" start="0.5"/>
    <Float64 name="u" valueReference="2" description="Input signal" causality="input" variability="continuous" unit="V" start="0.0"/>
    <Float64 name="y" valueReference="3" description="Filtered output" causality="output" variability="continuous" unit="V"/>
    <Float64 name="y0" valueReference="4" description="Initial value of y" causality="parameter" variability="fixed" unit="V" min="-1000.0" max="1000.0" start="0.0"/>
    <Int32 name="steps" valueReference="5" description="Number of completed steps" causality="output" variability="discrete"/>
    <Boolean name="enabled" valueReference="6" description="Filter enabled" causality="parameter" variability="tunable" start="true"/>
    <Float64 name="gain" valueReference="7" description="Output gains" causality="parameter" variability="fixed" min="-10.0" max="10.0" start="1.0 2.0">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="y_gain" valueReference="8" description="Gained outputs" causality="output" variability="continuous" unit="V">
      <Dimension start="2"/>
    </Float64>
    <String name="label" valueReference="9" description="Free-text label" causality="parameter" variability="fixed">
      <Start value="lowpass"/>
    </String>
    <Float64 name="max_step" valueReference="10" description="Steps longer than this are discarded (0: no limit)" causality="parameter" variability="fixed" unit="s" min="0.0" start="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="8"/>
  </ModelStructure>
</fmiModelDescription>
