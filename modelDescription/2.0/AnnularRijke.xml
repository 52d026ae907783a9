<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AnnularRijke" guid="{b6ed908d-38bd-cbb4-b1e3-5a59e1cf296a}" description="Annular Rijke tube (Gelbert et al. 2012): 976-state acoustic network of 12 heated tubes and an annulus, with heat-release saturation and noise" author="rijke project" version="0.1.0" license="MIT" generationTool="rijke-fmi-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="AnnularRijke" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="m/(s.V)">
      <BaseUnit kg="-1" m="-1" s="2" A="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Calling sequence and state changes"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logAll" description="Enables all categories"/>
    <Category name="logModel" description="Plant construction and stepping messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="15.0" stepSize="0.0001220703125"/>
  <ModelVariables>
    <ScalarVariable name="v_act[1]" valueReference="0" description="Speaker voltage; speaker j at 30 + (j-1) 60 deg" causality="input" variability="continuous">
      <Real unit="V" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v_act[2]" valueReference="1" description="Speaker voltage; speaker j at 30 + (j-1) 60 deg" causality="input" variability="continuous">
      <Real unit="V" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v_act[3]" valueReference="2" description="Speaker voltage; speaker j at 30 + (j-1) 60 deg" causality="input" variability="continuous">
      <Real unit="V" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v_act[4]" valueReference="3" description="Speaker voltage; speaker j at 30 + (j-1) 60 deg" causality="input" variability="continuous">
      <Real unit="V" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v_act[5]" valueReference="4" description="Speaker voltage; speaker j at 30 + (j-1) 60 deg" causality="input" variability="continuous">
      <Real unit="V" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v_act[6]" valueReference="5" description="Speaker voltage; speaker j at 30 + (j-1) 60 deg" causality="input" variability="continuous">
      <Real unit="V" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[1]" valueReference="6" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[2]" valueReference="7" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[3]" valueReference="8" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[4]" valueReference="9" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[5]" valueReference="10" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[6]" valueReference="11" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[7]" valueReference="12" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[8]" valueReference="13" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[9]" valueReference="14" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[10]" valueReference="15" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[11]" valueReference="16" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_mic[12]" valueReference="17" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_m5c" valueReference="18" description="Modal pressure cos m=5: e_mic(cos 5)^T p_mic" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_m5s" valueReference="19" description="Modal pressure sin m=5: e_mic(sin 5)^T p_mic" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="p_m6c" valueReference="20" description="Modal pressure cos m=6: e_mic(cos 6)^T p_mic" causality="output" variability="continuous">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="hot" valueReference="21" description="Heating grids on (T_ds downstream); off: the downstream gas is at T_us" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="T_us" valueReference="22" description="Upstream (cold) gas temperature" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="T_ds" valueReference="23" description="Downstream (hot) gas temperature, grids and annulus (used when hot)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="ct" valueReference="24" description="Heat-release time constant of F(s) = 0.5/(1 + s ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="alpha" valueReference="25" description="Annulus modal damping factor: alpha_ml = alpha omega_ml" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="u_sat" valueReference="26" description="Saturation of each grid's heat-release input u_us" causality="parameter" variability="fixed">
      <Real unit="m/s" min="1e-6" max="100.0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="noise_rms" valueReference="27" description="RMS of the white noise at each grid's downstream velocity (new sample every 1/8192 s)" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0.0" max="10.0" start="1e-5"/>
    </ScalarVariable>
    <ScalarVariable name="noise_seed" valueReference="28" description="Seed of the deterministic noise generator" causality="parameter" variability="fixed">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="a0_m5c" valueReference="29" description="Initial amplitude along the unstable cos m=5 eigenvector (phase 0); 0 with the others: start from rest" causality="parameter" variability="fixed">
      <Real unit="Pa" min="-100000.0" max="100000.0" start="50.0"/>
    </ScalarVariable>
    <ScalarVariable name="a0_m5s" valueReference="30" description="Initial amplitude along the unstable sin m=5 eigenvector, a quarter period behind cos m=5" causality="parameter" variability="fixed">
      <Real unit="Pa" min="-100000.0" max="100000.0" start="50.0"/>
    </ScalarVariable>
    <ScalarVariable name="a0_m6c" valueReference="31" description="Initial amplitude along the unstable cos m=6 eigenvector (phase 0)" causality="parameter" variability="fixed">
      <Real unit="Pa" min="-100000.0" max="100000.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="Lt" valueReference="32" description="Tube length, open end to annulus (all tubes)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="xg" valueReference="33" description="Grid position from the open end; xm &lt; xg &lt; Lt" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="xm" valueReference="34" description="Microphone position from the open end; xm &lt; xg" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="Rt" valueReference="35" description="Tube inner radius" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="La" valueReference="36" description="Annulus axial length" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="10.0" start="0.605"/>
    </ScalarVariable>
    <ScalarVariable name="R_outer" valueReference="37" description="Annulus outer radius; R_inner &lt; R_outer" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="10.0" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="R_inner" valueReference="38" description="Annulus inner radius" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="10.0" start="0.32"/>
    </ScalarVariable>
    <ScalarVariable name="xsp" valueReference="39" description="Speaker axial position downstream of the annulus' upstream wall; xsp &lt;= La" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="10.0" start="0.04"/>
    </ScalarVariable>
    <ScalarVariable name="K_speaker" valueReference="40" description="Speaker gain K of G(s) = K (s/(s + 2 pi 200))^2 exp(-0.6 ms s)" causality="parameter" variability="fixed">
      <Real unit="m/(s.V)" min="0.001" max="1000000.0" start="400.0"/>
    </ScalarVariable>
    <ScalarVariable name="substeps" valueReference="41" description="Internal steps per 1/8192 s; the saturation excess is held over one internal step" causality="parameter" variability="fixed">
      <Integer min="1" max="64" start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
