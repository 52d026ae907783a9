<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AnnularRijke" instantiationToken="{525591f4-9436-2ae1-0e84-f1b0d5bc37cd}" description="Annular Rijke tube (Gelbert et al. 2012): 976-state acoustic network of 12 heated tubes and an annulus, with heat-release saturation and noise" author="rijke project" version="0.1.0" license="MIT" generationTool="rijke-fmi-export 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="AnnularRijke" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" canHandleVariableCommunicationStepSize="true"/>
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
    <Category name="logStatusWarning" description="Messages with status fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi3Discard"/>
    <Category name="logStatusError" description="Messages with status fmi3Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi3Fatal"/>
    <Category name="logAll" description="Enables all categories"/>
    <Category name="logModel" description="Plant construction and stepping messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="15.0" stepSize="0.0001220703125"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="v_act" valueReference="1" description="Speaker voltage; speaker j at 30 + (j-1) 60 deg" causality="input" variability="continuous" unit="V" min="-1000.0" max="1000.0" start="0.0 0.0 0.0 0.0 0.0 0.0">
      <Dimension start="6"/>
    </Float64>
    <Float64 name="p_mic" valueReference="2" description="Acoustic pressure at microphone k (tube k at (k-1) 30 deg, 45 mm upstream of the grid)" causality="output" variability="continuous" unit="Pa">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="p_m5c" valueReference="3" description="Modal pressure cos m=5: e_mic(cos 5)^T p_mic" causality="output" variability="continuous" unit="Pa"/>
    <Float64 name="p_m5s" valueReference="4" description="Modal pressure sin m=5: e_mic(sin 5)^T p_mic" causality="output" variability="continuous" unit="Pa"/>
    <Float64 name="p_m6c" valueReference="5" description="Modal pressure cos m=6: e_mic(cos 6)^T p_mic" causality="output" variability="continuous" unit="Pa"/>
    <Boolean name="hot" valueReference="6" description="Heating grids on (T_ds downstream); off: the downstream gas is at T_us" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="T_us" valueReference="7" description="Upstream (cold) gas temperature" causality="parameter" variability="fixed" unit="K" min="100.0" max="2000.0" start="296.0"/>
    <Float64 name="T_ds" valueReference="8" description="Downstream (hot) gas temperature, grids and annulus (used when hot)" causality="parameter" variability="fixed" unit="K" min="100.0" max="2000.0" start="374.0"/>
    <Float64 name="ct" valueReference="9" description="Heat-release time constant of F(s) = 0.5/(1 + s ct)" causality="parameter" variability="fixed" unit="s" min="1e-6" max="1.0" start="0.00029"/>
    <Float64 name="alpha" valueReference="10" description="Annulus modal damping factor: alpha_ml = alpha omega_ml" causality="parameter" variability="fixed" unit="1" min="0.0" max="1.0" start="0.02"/>
    <Float64 name="u_sat" valueReference="11" description="Saturation of each grid's heat-release input u_us" causality="parameter" variability="fixed" unit="m/s" min="1e-6" max="100.0" start="0.25"/>
    <Float64 name="noise_rms" valueReference="12" description="RMS of the white noise at each grid's downstream velocity (new sample every 1/8192 s)" causality="parameter" variability="fixed" unit="m/s" min="0.0" max="10.0" start="1e-5"/>
    <Int32 name="noise_seed" valueReference="13" description="Seed of the deterministic noise generator" causality="parameter" variability="fixed" min="0" max="2147483647" start="1"/>
    <Float64 name="a0_m5c" valueReference="14" description="Initial amplitude along the unstable cos m=5 eigenvector (phase 0); 0 with the others: start from rest" causality="parameter" variability="fixed" unit="Pa" min="-100000.0" max="100000.0" start="50.0"/>
    <Float64 name="a0_m5s" valueReference="15" description="Initial amplitude along the unstable sin m=5 eigenvector, a quarter period behind cos m=5" causality="parameter" variability="fixed" unit="Pa" min="-100000.0" max="100000.0" start="50.0"/>
    <Float64 name="a0_m6c" valueReference="16" description="Initial amplitude along the unstable cos m=6 eigenvector (phase 0)" causality="parameter" variability="fixed" unit="Pa" min="-100000.0" max="100000.0" start="100.0"/>
    <Float64 name="Lt" valueReference="17" description="Tube length, open end to annulus (all tubes)" causality="parameter" variability="fixed" unit="m" min="0.01" max="5.0" start="0.29"/>
    <Float64 name="xg" valueReference="18" description="Grid position from the open end; xm &lt; xg &lt; Lt" causality="parameter" variability="fixed" unit="m" min="0.001" max="5.0" start="0.09"/>
    <Float64 name="xm" valueReference="19" description="Microphone position from the open end; xm &lt; xg" causality="parameter" variability="fixed" unit="m" min="0.001" max="5.0" start="0.045"/>
    <Float64 name="Rt" valueReference="20" description="Tube inner radius" causality="parameter" variability="fixed" unit="m" min="0.001" max="0.5" start="0.03"/>
    <Float64 name="La" valueReference="21" description="Annulus axial length" causality="parameter" variability="fixed" unit="m" min="0.01" max="10.0" start="0.605"/>
    <Float64 name="R_outer" valueReference="22" description="Annulus outer radius; R_inner &lt; R_outer" causality="parameter" variability="fixed" unit="m" min="0.01" max="10.0" start="0.4"/>
    <Float64 name="R_inner" valueReference="23" description="Annulus inner radius" causality="parameter" variability="fixed" unit="m" min="0.001" max="10.0" start="0.32"/>
    <Float64 name="xsp" valueReference="24" description="Speaker axial position downstream of the annulus' upstream wall; xsp &lt;= La" causality="parameter" variability="fixed" unit="m" min="0.0" max="10.0" start="0.04"/>
    <Float64 name="K_speaker" valueReference="25" description="Speaker gain K of G(s) = K (s/(s + 2 pi 200))^2 exp(-0.6 ms s)" causality="parameter" variability="fixed" unit="m/(s.V)" min="0.001" max="1000000.0" start="400.0"/>
    <Int32 name="substeps" valueReference="26" description="Internal steps per 1/8192 s; the saturation excess is held over one internal step" causality="parameter" variability="fixed" min="1" max="64" start="1"/>
    <Float64 name="heat_gain" valueReference="27" description="Heat-release gain g of F(s) = g/(1 + s ct), all tubes (Eq. 10: 0.5)" causality="parameter" variability="fixed" unit="1" min="0.0" max="10.0" start="0.5"/>
    <Float64 name="tube_Lt" valueReference="28" description="Length of tube k: Lt_k = Lt tube_Lt[k] / start(tube_Lt)" causality="parameter" variability="fixed" unit="m" min="0.01" max="5.0" start="0.29 0.29 0.29 0.29 0.29 0.29 0.29 0.29 0.29 0.29 0.29 0.29">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="tube_xg" valueReference="29" description="Grid position in tube k: xg_k = xg tube_xg[k] / start(tube_xg); xm_k &lt; xg_k &lt; Lt_k" causality="parameter" variability="fixed" unit="m" min="0.001" max="5.0" start="0.09 0.09 0.09 0.09 0.09 0.09 0.09 0.09 0.09 0.09 0.09 0.09">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="tube_xm" valueReference="30" description="Microphone position in tube k: xm_k = xm tube_xm[k] / start(tube_xm)" causality="parameter" variability="fixed" unit="m" min="0.001" max="5.0" start="0.045 0.045 0.045 0.045 0.045 0.045 0.045 0.045 0.045 0.045 0.045 0.045">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="tube_Rt" valueReference="31" description="Inner radius of tube k: Rt_k = Rt tube_Rt[k] / start(tube_Rt)" causality="parameter" variability="fixed" unit="m" min="0.001" max="0.5" start="0.03 0.03 0.03 0.03 0.03 0.03 0.03 0.03 0.03 0.03 0.03 0.03">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="tube_T_us" valueReference="32" description="Upstream gas temperature in tube k: T_us tube_T_us[k] / start(tube_T_us)" causality="parameter" variability="fixed" unit="K" min="100.0" max="2000.0" start="296.0 296.0 296.0 296.0 296.0 296.0 296.0 296.0 296.0 296.0 296.0 296.0">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="tube_T_ds" valueReference="33" description="Downstream gas temperature in tube k (used when hot): T_ds tube_T_ds[k] / start(tube_T_ds); the annulus stays at T_ds" causality="parameter" variability="fixed" unit="K" min="100.0" max="2000.0" start="374.0 374.0 374.0 374.0 374.0 374.0 374.0 374.0 374.0 374.0 374.0 374.0">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="tube_ct" valueReference="34" description="Heat-release time constant of grid k: ct tube_ct[k] / start(tube_ct)" causality="parameter" variability="fixed" unit="s" min="1e-6" max="1.0" start="0.00029 0.00029 0.00029 0.00029 0.00029 0.00029 0.00029 0.00029 0.00029 0.00029 0.00029 0.00029">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="tube_heat_gain" valueReference="35" description="Heat-release gain of grid k: heat_gain tube_heat_gain[k] / start(tube_heat_gain)" causality="parameter" variability="fixed" unit="1" min="0.0" max="10.0" start="0.5 0.5 0.5 0.5 0.5 0.5 0.5 0.5 0.5 0.5 0.5 0.5">
      <Dimension start="12"/>
    </Float64>
    <Int32 name="eig_count" valueReference="36" description="Eigenvalues of the rig near the unstable modes: 540-580 Hz, decaying slower than 20 1/s, by frequency (from the plant's decomposition)" causality="calculatedParameter" variability="fixed"/>
    <String name="eig_labels" valueReference="37" description="Their labels, comma-separated: m5a, m5b (the m=5 pair, lower frequency first), m6, other (controlled patterns under half of the eigenvector's microphone pressure)" causality="calculatedParameter" variability="fixed"/>
    <Float64 name="eig_freq" valueReference="38" description="Frequency of eigenvalue k (0 beyond eig_count)" causality="calculatedParameter" variability="fixed" unit="Hz">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="eig_growth_rate" valueReference="39" description="Real part of eigenvalue k: positive grows (0 beyond eig_count)" causality="calculatedParameter" variability="fixed" unit="1/s">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="eig_fraction_m5c" valueReference="40" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=5 pattern" causality="calculatedParameter" variability="fixed" unit="1">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="eig_fraction_m5s" valueReference="41" description="Fraction of eigenvector k's |p_mic|^2 in the sin m=5 pattern" causality="calculatedParameter" variability="fixed" unit="1">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="eig_fraction_m6c" valueReference="42" description="Fraction of eigenvector k's |p_mic|^2 in the cos m=6 pattern" causality="calculatedParameter" variability="fixed" unit="1">
      <Dimension start="8"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="37"/>
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
  </ModelStructure>
</fmiModelDescription>
