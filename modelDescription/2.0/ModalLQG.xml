<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ModalLQG" guid="{2240a020-1b65-f852-9859-c6d211e67be9}" description="Modal LQG controllers of the annular Rijke tube (Gelbert et al. 2012): cos/sin m=5 and cos m=6, sampled at the design's rate (8192 Hz)" author="rijke project" version="0.1.0" license="MIT" generationTool="rijke-fmi-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ModalLQG" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logAll" description="Enables all categories"/>
    <Category name="logModel" description="Controller loading and switching messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="15.0" stepSize="0.0001220703125"/>
  <ModelVariables>
    <ScalarVariable name="p_mic[1]" valueReference="0" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous">
      <Real unit="Pa" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[2]" valueReference="1" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous">
      <Real unit="Pa" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[3]" valueReference="2" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous">
      <Real unit="Pa" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[4]" valueReference="3" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous">
      <Real unit="Pa" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[5]" valueReference="4" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous">
      <Real unit="Pa" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[6]" valueReference="5" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous">
      <Real unit="Pa" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[7]" valueReference="6" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous">
      <Real unit="Pa" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[8]" valueReference="7" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous">
      <Real unit="Pa" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[9]" valueReference="8" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous">
      <Real unit="Pa" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[10]" valueReference="9" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous">
      <Real unit="Pa" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[11]" valueReference="10" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous">
      <Real unit="Pa" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[12]" valueReference="11" description="Microphone pressure k (tube k at (k-1) 30 deg), sampled at the controller's instants" causality="input" variability="continuous">
      <Real unit="Pa" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v_act[1]" valueReference="12" description="Speaker voltage j (speaker at 30 + (j-1) 60 deg), held between samples" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="v_act[2]" valueReference="13" description="Speaker voltage j (speaker at 30 + (j-1) 60 deg), held between samples" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="v_act[3]" valueReference="14" description="Speaker voltage j (speaker at 30 + (j-1) 60 deg), held between samples" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="v_act[4]" valueReference="15" description="Speaker voltage j (speaker at 30 + (j-1) 60 deg), held between samples" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="v_act[5]" valueReference="16" description="Speaker voltage j (speaker at 30 + (j-1) 60 deg), held between samples" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="v_act[6]" valueReference="17" description="Speaker voltage j (speaker at 30 + (j-1) 60 deg), held between samples" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="y_m5c" valueReference="18" description="Measured modal pressure cos m=5 at the last sample" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="y_m5s" valueReference="19" description="Measured modal pressure sin m=5 at the last sample" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="y_m6c" valueReference="20" description="Measured modal pressure cos m=6 at the last sample" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="u_m5c" valueReference="21" description="Applied modal voltage of the cos m=5 controller (0 while inactive)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="u_m5s" valueReference="22" description="Applied modal voltage of the sin m=5 controller (0 while inactive)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="u_m6c" valueReference="23" description="Applied modal voltage of the cos m=6 controller (0 while inactive)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="enable_m5c" valueReference="24" description="cos m=5 controller enabled (active from t_on_m5c)" causality="parameter" variability="tunable">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="enable_m5s" valueReference="25" description="sin m=5 controller enabled (active from t_on_m5s)" causality="parameter" variability="tunable">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="enable_m6c" valueReference="26" description="cos m=6 controller enabled (active from t_on_m6c)" causality="parameter" variability="tunable">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="t_on_m5c" valueReference="27" description="Switch-on time of the cos m=5 controller; before it the estimator runs, the output is zero" causality="parameter" variability="tunable">
      <Real unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="t_on_m5s" valueReference="28" description="Switch-on time of the sin m=5 controller" causality="parameter" variability="tunable">
      <Real unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="t_on_m6c" valueReference="29" description="Switch-on time of the cos m=6 controller" causality="parameter" variability="tunable">
      <Real unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sample_period" valueReference="30" description="Controller sample period: 1/sample_rate_hz of resources/design.json (1/8192 s for the paper's design)" causality="calculatedParameter" variability="fixed">
      <Real unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="31"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
