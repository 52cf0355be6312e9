<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="SpurGearMesh"
  guid="{4646b9dc-4fa7-4343-8743-bc8322890147}"
  description="Dimensionless spur gear mesh with time-varying stiffness, transmission-error excitation and thermal backlash (eq. 27), integrated semi-analytically (exact linear maps between contact switchings) or by DOP853 with contact-event location"
  author="the gearfmu developers"
  version="2.4.0"
  copyright="Copyright (c) 2026 the gearfmu developers"
  license="MIT License (documentation/licenses/LICENSE.txt)"
  generationTool="gearfmu 0.1.0"
  generationDateAndTime="2026-12-24T00:00:00Z"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="SpurGearMesh"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="false"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="fmi2_layer.c"/>
      <File name="instance.c"/>
      <File name="fmu_state.c"/>
      <File name="gf_common.c"/>
      <File name="model.c"/>
      <File name="integrator.c"/>
      <File name="semi_analytic.c"/>
      <File name="gear_physics.c"/>
      <File name="spur_gear_mesh.c"/>
    </SourceFiles>
  </CoSimulation>

  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1e+03"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
    </Unit>
    <Unit name="1/K">
      <BaseUnit K="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="Errors: rejected calls and values"/>
    <Category name="logStatusDiscard" description="Discarded steps (unbounded motion)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logCalls" description="Every FMI call (debug logging)"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="62.83185307179586" stepSize="0.12566370614359174"/>

  <VendorAnnotations>
    <Tool name="gearfmu">
      <Roles state="x v" initialState="x0 v0" exponents="lyap_sum lyap_sum2" contact="contact" force="mesh_force" clearance="b_eff" frequency="omega_h" temperature="dT" key="s xi dT" stm="stm_xx stm_xv stm_vx stm_vv" extremes="x_lo x_hi" tangents="tangents" damping="xi" tolerance="rtol"/>
    </Tool>
  </VendorAnnotations>

  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="s" valueReference="0" causality="parameter" variability="fixed" initial="exact" description="Time-varying stiffness coefficient k_a/k_m (first harmonic)">
      <Real start="0.1"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="s2" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="Second stiffness harmonic amplitude k_2/k_m">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="s3" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Third stiffness harmonic amplitude k_3/k_m">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="xi" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Mesh damping ratio">
      <Real min="0" start="0.05"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="F_m" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="Dimensionless mean load">
      <Real start="0.1"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="F_h" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Dimensionless transmission-error amplitude">
      <Real start="0.05"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="omega_h" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Dimensionless mesh frequency omega_h/omega_0">
      <Real min="0" start="1"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="phi_h" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Phase of the error excitation relative to the stiffness">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="b" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="Dimensionless nominal half backlash (cold)">
      <Real min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="module" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="Gear module m">
      <Real unit="m" displayUnit="mm" min="0" start="0.005"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="z1" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="Number of teeth of the driving gear">
      <Integer min="1" start="20"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="z2" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="Number of teeth of the driven gear">
      <Integer min="1" start="40"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="alpha" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Pressure angle">
      <Real unit="rad" displayUnit="deg" min="0" max="1.5707963267948966" start="0.3490658503988659"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="gamma" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Linear thermal expansion coefficient of the gears">
      <Real unit="1/K" min="0" start="1.2e-05"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="b_c" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="Displacement length scale b_c (nominal backlash 2 b b_c)">
      <Real unit="m" displayUnit="mm" min="0" start="0.0002"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="x0" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="Initial dimensionless transmission error">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="v0" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="Initial dimensionless velocity">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="rtol" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="Relative tolerance of the DOP853 integrator (method = 1)">
      <Real min="1e-15" max="1" start="1e-09"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="atol" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="Absolute tolerance of the DOP853 integrator (method = 1)">
      <Real min="0" start="1e-12"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="x_max" valueReference="19" causality="parameter" variability="fixed" initial="exact" description="Bound on |x|: beyond it doStep returns fmi2Discard (unbounded motion)">
      <Real min="0" start="1e+03"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="dT" valueReference="20" causality="input" variability="continuous" description="Gear temperature rise Delta T_1">
      <Real unit="K" start="5e+01"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="x" valueReference="21" causality="output" variability="continuous" initial="calculated" description="Dimensionless dynamic transmission error">
      <Real/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="v" valueReference="22" causality="output" variability="continuous" initial="calculated" description="Dimensionless velocity dx/dt">
      <Real/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="b_eff" valueReference="23" causality="output" variability="continuous" initial="calculated" description="Effective dimensionless half backlash b' = b - Delta_b1/(2 b_c)">
      <Real/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="delta_b" valueReference="24" causality="output" variability="continuous" initial="calculated" description="Thermal reduction of backlash Delta_b1 (eq. 6)">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="mesh_force" valueReference="25" causality="output" variability="continuous" initial="calculated" description="Dimensionless elastic mesh force k(t) f'(x)">
      <Real/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="contact" valueReference="26" causality="output" variability="discrete" initial="calculated" description="Contact: +1 drive side, 0 separated, -1 back side">
      <Integer/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="lyap_sum" valueReference="27" causality="output" variability="continuous" initial="calculated" description="Accumulated ln stretch of the first tangent vector since the start (NaN with tangents = 0) (Co-Simulation only: NaN under Model Exchange)">
      <Real/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="lyap_sum2" valueReference="28" causality="output" variability="continuous" initial="calculated" description="Accumulated ln stretch of the second (Gram-Schmidt) tangent vector (NaN with tangents = 0) (Co-Simulation only: NaN under Model Exchange)">
      <Real/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="n_steps" valueReference="29" causality="output" variability="discrete" initial="calculated" description="Accepted integrator steps (DOP853) or integrated sub-interval pieces (semi-analytic) since the start (Co-Simulation only: NaN under Model Exchange)">
      <Real/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="n_events" valueReference="30" causality="output" variability="discrete" initial="calculated" description="Located contact switchings since the start (Co-Simulation only: NaN under Model Exchange)">
      <Real/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="method" valueReference="31" causality="parameter" variability="fixed" initial="exact" description="Integrator: 0 semi-analytic (exact linear maps between contact switchings), 1 DOP853 with contact-event location">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="stm_xx" valueReference="32" causality="output" variability="discrete" initial="calculated" description="State-transition matrix of the last doStep: dx(end)/dx(start) (NaN with tangents &lt; 2) (Co-Simulation only: NaN under Model Exchange)">
      <Real/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="stm_xv" valueReference="33" causality="output" variability="discrete" initial="calculated" description="State-transition matrix of the last doStep: dx(end)/dv(start) (NaN with tangents &lt; 2) (Co-Simulation only: NaN under Model Exchange)">
      <Real/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="stm_vx" valueReference="34" causality="output" variability="discrete" initial="calculated" description="State-transition matrix of the last doStep: dv(end)/dx(start) (NaN with tangents &lt; 2) (Co-Simulation only: NaN under Model Exchange)">
      <Real/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="stm_vv" valueReference="35" causality="output" variability="discrete" initial="calculated" description="State-transition matrix of the last doStep: dv(end)/dv(start) (NaN with tangents &lt; 2) (Co-Simulation only: NaN under Model Exchange)">
      <Real/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="x_lo" valueReference="36" causality="output" variability="discrete" initial="calculated" description="Smallest x over the last doStep (turning points located) (NaN with tangents &lt; 2) (Co-Simulation only: NaN under Model Exchange)">
      <Real/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="x_hi" valueReference="37" causality="output" variability="discrete" initial="calculated" description="Largest x over the last doStep (turning points located) (NaN with tangents &lt; 2) (Co-Simulation only: NaN under Model Exchange)">
      <Real/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="max_steps_per_call" valueReference="38" causality="parameter" variability="tunable" initial="exact" description="Work limit of one doStep: integrator steps (method = 1) or sub-interval pieces (method = 0) beyond which it stops and returns fmi2Discard at the time reached (fmi2LastSuccessfulTime)">
      <Integer min="1" max="2147483647" start="7000000"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="tangents" valueReference="39" causality="parameter" variability="fixed" initial="exact" description="What is integrated beside x and v: 0 nothing, 1 the two Lyapunov tangent vectors (lyap_sum, lyap_sum2), 2 also the state-transition matrix and the extremes of x (stm_*, x_lo, x_hi); the outputs left out read NaN. With method = 0 x and v are the same bit for bit for every value; DOP853 (method = 1) controls its step by the integrated tangents too, so its steps differ">
      <Integer min="0" max="2" start="2"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="der(v)" valueReference="40" causality="local" variability="continuous" description="Acceleration dv/dt: F_m + F_h omega_h^2 sin(omega_h t + phi_h) - 2 xi v - k(t) f'(x)">
      <Real/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="gap_drive" valueReference="41" causality="local" variability="continuous" description="Event indicator x - b': zero where the drive flanks meet or part">
      <Real/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="gap_back" valueReference="42" causality="local" variability="continuous" description="Event indicator x + b': zero where the back flanks meet or part">
      <Real/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="split_temperatures" valueReference="43" causality="parameter" variability="fixed" initial="exact" description="0: both gears at dT with gamma, a housing that does not expand (eq. 6); 1: the pinion at dT with gamma, the wheel at dT_2 with gamma_2, the housing (centre distance) at dT_h with gamma_h">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="gamma_2" valueReference="44" causality="parameter" variability="fixed" initial="exact" description="Linear thermal expansion coefficient of the wheel (split_temperatures = 1)">
      <Real unit="1/K" min="0" start="1.2e-05"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="gamma_h" valueReference="45" causality="parameter" variability="fixed" initial="exact" description="Linear thermal expansion coefficient of the housing (split_temperatures = 1; aluminium about 2.3e-5)">
      <Real unit="1/K" min="0" start="1.2e-05"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="dT_2" valueReference="46" causality="input" variability="continuous" description="Wheel temperature rise (split_temperatures = 1)">
      <Real unit="K" start="5e+01"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="dT_h" valueReference="47" causality="input" variability="continuous" description="Housing temperature rise: its expansion opens the centre distance (split_temperatures = 1)">
      <Real unit="K" start="0"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="22" dependencies="" dependenciesKind=""/>
      <Unknown index="23" dependencies="" dependenciesKind=""/>
      <Unknown index="24" dependencies="21 47 48" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="25" dependencies="21 47 48" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="26" dependencies="21 47 48" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="27" dependencies="21 47 48" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="28" dependencies="" dependenciesKind=""/>
      <Unknown index="29" dependencies="" dependenciesKind=""/>
      <Unknown index="30" dependencies="" dependenciesKind=""/>
      <Unknown index="31" dependencies="" dependenciesKind=""/>
      <Unknown index="33" dependencies="" dependenciesKind=""/>
      <Unknown index="34" dependencies="" dependenciesKind=""/>
      <Unknown index="35" dependencies="" dependenciesKind=""/>
      <Unknown index="36" dependencies="" dependenciesKind=""/>
      <Unknown index="37" dependencies="" dependenciesKind=""/>
      <Unknown index="38" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="22" dependencies="16" dependenciesKind="dependent"/>
      <Unknown index="23" dependencies="17" dependenciesKind="dependent"/>
      <Unknown index="24" dependencies="9 10 11 12 13 14 15 21 44 45 46 47 48" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="25" dependencies="10 11 12 13 14 21 44 45 46 47 48" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="26" dependencies="1 2 3 7 9 10 11 12 13 14 15 16 21 44 45 46 47 48" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="27" dependencies="9 10 11 12 13 14 15 16 17 21 44 45 46 47 48" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="28" dependencies="" dependenciesKind=""/>
      <Unknown index="29" dependencies="" dependenciesKind=""/>
      <Unknown index="30" dependencies="" dependenciesKind=""/>
      <Unknown index="31" dependencies="" dependenciesKind=""/>
      <Unknown index="33" dependencies="" dependenciesKind=""/>
      <Unknown index="34" dependencies="" dependenciesKind=""/>
      <Unknown index="35" dependencies="" dependenciesKind=""/>
      <Unknown index="36" dependencies="" dependenciesKind=""/>
      <Unknown index="37" dependencies="16" dependenciesKind="dependent"/>
      <Unknown index="38" dependencies="16" dependenciesKind="dependent"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
