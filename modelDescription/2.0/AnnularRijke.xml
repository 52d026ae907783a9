<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AnnularRijke" guid="{e905a81f-4073-b2a8-e3c4-e7b888e03c4e}" description="Annular Rijke tube (Gelbert et al. 2012): 976-state acoustic network of 12 heated tubes and an annulus, with heat-release saturation and noise" author="rijke project" version="0.1.0" license="MIT" generationTool="rijke-fmi-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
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
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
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
    <ScalarVariable name="heat_gain" valueReference="42" description="Heat-release gain g of F(s) = g/(1 + s ct), all tubes (Eq. 10: 0.5)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Lt[1]" valueReference="43" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Lt[2]" valueReference="44" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Lt[3]" valueReference="45" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Lt[4]" valueReference="46" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Lt[5]" valueReference="47" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Lt[6]" valueReference="48" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Lt[7]" valueReference="49" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Lt[8]" valueReference="50" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Lt[9]" valueReference="51" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Lt[10]" valueReference="52" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Lt[11]" valueReference="53" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Lt[12]" valueReference="54" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.01" max="5.0" start="0.29"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xg[1]" valueReference="55" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xg[2]" valueReference="56" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xg[3]" valueReference="57" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xg[4]" valueReference="58" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xg[5]" valueReference="59" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xg[6]" valueReference="60" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xg[7]" valueReference="61" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xg[8]" valueReference="62" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xg[9]" valueReference="63" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xg[10]" valueReference="64" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xg[11]" valueReference="65" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xg[12]" valueReference="66" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.09"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xm[1]" valueReference="67" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xm[2]" valueReference="68" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xm[3]" valueReference="69" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xm[4]" valueReference="70" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xm[5]" valueReference="71" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xm[6]" valueReference="72" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xm[7]" valueReference="73" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xm[8]" valueReference="74" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xm[9]" valueReference="75" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xm[10]" valueReference="76" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xm[11]" valueReference="77" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="tube_xm[12]" valueReference="78" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="5.0" start="0.045"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Rt[1]" valueReference="79" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Rt[2]" valueReference="80" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Rt[3]" valueReference="81" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Rt[4]" valueReference="82" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Rt[5]" valueReference="83" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Rt[6]" valueReference="84" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Rt[7]" valueReference="85" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Rt[8]" valueReference="86" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Rt[9]" valueReference="87" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Rt[10]" valueReference="88" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Rt[11]" valueReference="89" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="tube_Rt[12]" valueReference="90" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="0.5" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_us[1]" valueReference="91" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_us[2]" valueReference="92" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_us[3]" valueReference="93" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_us[4]" valueReference="94" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_us[5]" valueReference="95" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_us[6]" valueReference="96" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_us[7]" valueReference="97" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_us[8]" valueReference="98" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_us[9]" valueReference="99" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_us[10]" valueReference="100" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_us[11]" valueReference="101" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_us[12]" valueReference="102" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="296.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_ds[1]" valueReference="103" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_ds[2]" valueReference="104" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_ds[3]" valueReference="105" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_ds[4]" valueReference="106" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_ds[5]" valueReference="107" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_ds[6]" valueReference="108" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_ds[7]" valueReference="109" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_ds[8]" valueReference="110" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_ds[9]" valueReference="111" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_ds[10]" valueReference="112" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_ds[11]" valueReference="113" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_T_ds[12]" valueReference="114" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed">
      <Real unit="K" min="100.0" max="2000.0" start="374.0"/>
    </ScalarVariable>
    <ScalarVariable name="tube_ct[1]" valueReference="115" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="tube_ct[2]" valueReference="116" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="tube_ct[3]" valueReference="117" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="tube_ct[4]" valueReference="118" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="tube_ct[5]" valueReference="119" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="tube_ct[6]" valueReference="120" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="tube_ct[7]" valueReference="121" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="tube_ct[8]" valueReference="122" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="tube_ct[9]" valueReference="123" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="tube_ct[10]" valueReference="124" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="tube_ct[11]" valueReference="125" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="tube_ct[12]" valueReference="126" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.00029"/>
    </ScalarVariable>
    <ScalarVariable name="tube_heat_gain[1]" valueReference="127" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tube_heat_gain[2]" valueReference="128" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tube_heat_gain[3]" valueReference="129" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tube_heat_gain[4]" valueReference="130" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tube_heat_gain[5]" valueReference="131" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tube_heat_gain[6]" valueReference="132" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tube_heat_gain[7]" valueReference="133" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tube_heat_gain[8]" valueReference="134" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tube_heat_gain[9]" valueReference="135" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tube_heat_gain[10]" valueReference="136" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tube_heat_gain[11]" valueReference="137" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tube_heat_gain[12]" valueReference="138" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="eig_count" valueReference="139" description="Eigenvalues of the rig near the unstable modes: 540-580 Hz, decaying slower than 20 1/s, by frequency (from the plant's decomposition)" causality="calculatedParameter" variability="fixed">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="eig_labels" valueReference="140" description="Their labels, comma-separated: m5a, m5b (the m=5 pair, lower frequency first), m6, other (controlled patterns under half of the eigenvector's microphone pressure)" causality="calculatedParameter" variability="fixed">
      <String/>
    </ScalarVariable>
    <ScalarVariable name="eig_freq[1]" valueReference="141" description="Frequency of eigenvalue k (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="eig_freq[2]" valueReference="142" description="Frequency of eigenvalue k (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="eig_freq[3]" valueReference="143" description="Frequency of eigenvalue k (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="eig_freq[4]" valueReference="144" description="Frequency of eigenvalue k (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="eig_freq[5]" valueReference="145" description="Frequency of eigenvalue k (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="eig_freq[6]" valueReference="146" description="Frequency of eigenvalue k (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="eig_freq[7]" valueReference="147" description="Frequency of eigenvalue k (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="eig_freq[8]" valueReference="148" description="Frequency of eigenvalue k (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="eig_growth_rate[1]" valueReference="149" description="Real part of eigenvalue k: positive grows (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="eig_growth_rate[2]" valueReference="150" description="Real part of eigenvalue k: positive grows (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="eig_growth_rate[3]" valueReference="151" description="Real part of eigenvalue k: positive grows (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="eig_growth_rate[4]" valueReference="152" description="Real part of eigenvalue k: positive grows (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="eig_growth_rate[5]" valueReference="153" description="Real part of eigenvalue k: positive grows (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="eig_growth_rate[6]" valueReference="154" description="Real part of eigenvalue k: positive grows (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="eig_growth_rate[7]" valueReference="155" description="Real part of eigenvalue k: positive grows (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="eig_growth_rate[8]" valueReference="156" description="Real part of eigenvalue k: positive grows (0 beyond eig_count)" causality="calculatedParameter" variability="fixed">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5c[1]" valueReference="157" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5c[2]" valueReference="158" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5c[3]" valueReference="159" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5c[4]" valueReference="160" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5c[5]" valueReference="161" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5c[6]" valueReference="162" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5c[7]" valueReference="163" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5c[8]" valueReference="164" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5s[1]" valueReference="165" description="Fraction of eigenvector k's |p_mic|^2 in the sin m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5s[2]" valueReference="166" description="Fraction of eigenvector k's |p_mic|^2 in the sin m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5s[3]" valueReference="167" description="Fraction of eigenvector k's |p_mic|^2 in the sin m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5s[4]" valueReference="168" description="Fraction of eigenvector k's |p_mic|^2 in the sin m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5s[5]" valueReference="169" description="Fraction of eigenvector k's |p_mic|^2 in the sin m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5s[6]" valueReference="170" description="Fraction of eigenvector k's |p_mic|^2 in the sin m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5s[7]" valueReference="171" description="Fraction of eigenvector k's |p_mic|^2 in the sin m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m5s[8]" valueReference="172" description="Fraction of eigenvector k's |p_mic|^2 in the sin m=5 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m6c[1]" valueReference="173" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=6 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m6c[2]" valueReference="174" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=6 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m6c[3]" valueReference="175" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=6 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m6c[4]" valueReference="176" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=6 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m6c[5]" valueReference="177" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=6 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m6c[6]" valueReference="178" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=6 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m6c[7]" valueReference="179" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=6 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eig_fraction_m6c[8]" valueReference="180" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=6 pattern" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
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
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
      <Unknown index="152"/>
      <Unknown index="153"/>
      <Unknown index="154"/>
      <Unknown index="155"/>
      <Unknown index="156"/>
      <Unknown index="157"/>
      <Unknown index="158"/>
      <Unknown index="159"/>
      <Unknown index="160"/>
      <Unknown index="161"/>
      <Unknown index="162"/>
      <Unknown index="163"/>
      <Unknown index="164"/>
      <Unknown index="165"/>
      <Unknown index="166"/>
      <Unknown index="167"/>
      <Unknown index="168"/>
      <Unknown index="169"/>
      <Unknown index="170"/>
      <Unknown index="171"/>
      <Unknown index="172"/>
      <Unknown index="173"/>
      <Unknown index="174"/>
      <Unknown index="175"/>
      <Unknown index="176"/>
      <Unknown index="177"/>
      <Unknown index="178"/>
      <Unknown index="179"/>
      <Unknown index="180"/>
      <Unknown index="181"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
