<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ModalLQG" instantiationToken="{d1cc329a-f5c3-6184-64cf-12a2a1dd1a06}" description="Modal LQG controllers of the annular Rijke tube (Gelbert et al. 2012): cos/sin m=5 and cos m=6, sampled at the design's rate (8192 Hz)" author="rijke project" version="0.1.0" license="MIT" generationTool="rijke-fmi-export 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="ModalLQG" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Calling sequence and state changes"/>
    <Category name="logStatusWarning" description="Messages with status fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi3Discard"/>
    <Category name="logStatusError" description="Messages with status fmi3Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi3Fatal"/>
    <Category name="logAll" description="Enables all categories"/>
    <Category name="logModel" description="Controller loading and switching messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="15.0" stepSize="0.0001220703125"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="p_mic" valueReference="1" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous" unit="Pa" min="-10000000.0" max="10000000.0" start="0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="v_act" valueReference="2" description="Speaker voltage j (speaker at 30 + (j-1) 60 deg), held between samples" causality="output" variability="continuous" unit="V">
      <Dimension start="6"/>
    </Float64>
    <Float64 name="y_m5c" valueReference="3" description="Measured modal pressure cos m=5 at the last sample" causality="output" variability="continuous" unit="Pa"/>
    <Float64 name="y_m5s" valueReference="4" description="Measured modal pressure sin m=5 at the last sample" causality="output" variability="continuous" unit="Pa"/>
    <Float64 name="y_m6c" valueReference="5" description="Measured modal pressure cos m=6 at the last sample" causality="output" variability="continuous" unit="Pa"/>
    <Float64 name="u_m5c" valueReference="6" description="Applied modal voltage of the cos m=5 controller (0 while inactive)" causality="output" variability="continuous" unit="V"/>
    <Float64 name="u_m5s" valueReference="7" description="Applied modal voltage of the sin m=5 controller (0 while inactive)" causality="output" variability="continuous" unit="V"/>
    <Float64 name="u_m6c" valueReference="8" description="Applied modal voltage of the cos m=6 controller (0 while inactive)" causality="output" variability="continuous" unit="V"/>
    <Boolean name="enable_m5c" valueReference="9" description="cos m=5 controller enabled (active from t_on_m5c)" causality="parameter" variability="tunable" start="true"/>
    <Boolean name="enable_m5s" valueReference="10" description="sin m=5 controller enabled (active from t_on_m5s)" causality="parameter" variability="tunable" start="true"/>
    <Boolean name="enable_m6c" valueReference="11" description="cos m=6 controller enabled (active from t_on_m6c)" causality="parameter" variability="tunable" start="true"/>
    <Float64 name="t_on_m5c" valueReference="12" description="Switch-on time of the cos m=5 controller; before it the estimator runs, the output is zero" causality="parameter" variability="tunable" unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    <Float64 name="t_on_m5s" valueReference="13" description="Switch-on time of the sin m=5 controller" causality="parameter" variability="tunable" unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    <Float64 name="t_on_m6c" valueReference="14" description="Switch-on time of the cos m=6 controller" causality="parameter" variability="tunable" unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    <Float64 name="sample_period" valueReference="15" description="Controller sample period: 1/sample_rate_hz of resources/design.json (1/8192 s for the paper's design)" causality="calculatedParameter" variability="fixed" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="15"/>
  </ModelStructure>
</fmiModelDescription>
