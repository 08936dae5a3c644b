<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="VelocityFrictionObserver"
  guid="@GUID@"
  description="Observer of longitudinal and lateral velocity and tire-road friction coefficient from standard vehicle sensors (super-twisting tire-force observer plus nonlinear velocity/friction observer)"
  author="velocity-friction-observer contributors"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="velocity-friction-observer fmi2-build"
  generationDateAndTime="2026-12-14T00:00:00Z"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="VelocityFrictionObserver"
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
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N/rad">
      <BaseUnit kg="1" m="1" s="-2" rad="-1"/>
    </Unit>
    <Unit name="rad0.5/s1.5"/>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="rad/s3">
      <BaseUnit s="-3" rad="1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="1/kg">
      <BaseUnit kg="-1"/>
    </Unit>
    <Unit name="1/(N.s)">
      <BaseUnit kg="-1" m="-1" s="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m2/s3">
      <BaseUnit m="2" s="-3"/>
    </Unit>
    <Unit name="m2/s">
      <BaseUnit m="2" s="-1"/>
    </Unit>
    <Unit name="N2.s">
      <BaseUnit kg="2" m="2" s="-3"/>
    </Unit>
    <Unit name="m2/s5">
      <BaseUnit m="2" s="-5"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="ObserverMode">
      <Enumeration>
        <Item name="paper" value="1" description="Eq 29-31 of the paper with the right-turn sign fix"/>
        <Item name="extended" value="2" description="Front and rear axle residuals with the yaw-moment equation"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ExtendedEstimator">
      <Enumeration>
        <Item name="ekf" value="1" description="Extended Kalman filter on [vx, vy, mu] with front and rear axle residuals"/>
        <Item name="gaussNewton" value="2" description="Damped Gauss-Newton law on (vy, mu) on the same residuals"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="TireCurve">
      <Enumeration>
        <Item name="paper" value="1" description="Eq 4 of the paper: a cubic in the normalized slip, flat from its peak on"/>
        <Item name="magicFormula" value="2" description="Pacejka's Magic Formula with mfShape and mfCurvature, same cornering stiffness Cy and peak mu Fz: peaks earlier and falls off beyond the peak"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="InputFaultMode">
      <Enumeration>
        <Item name="error" value="1" description="A non-finite or out-of-range input makes fmi2SetReal return fmi2Error"/>
        <Item name="hold" value="2" description="Such an input, or a wheel-speed jump faster than maxWheelAcceleration, is replaced by its last valid value and counted in heldInputs"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors and discarded steps: invalid calls, arguments or values, and steps the model could not complete"/>
    <Category name="logEvents" description="State-machine transitions and FMU state operations"/>
    <Category name="logCalls" description="Every call of the FMI API (verbose)"/>
    <Category name="logHeldInputs" description="Sensor inputs held at their last valid value (inputFaultMode = hold): which, and how often, at most once per second of simulation time; each step that holds one returns fmi2Warning"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="ax" valueReference="1" causality="input" variability="continuous" description="Body longitudinal acceleration (accelerometer at the centre of gravity, x forward)">
      <Real unit="m/s2" start="0" min="-200" max="200"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="ay" valueReference="2" causality="input" variability="continuous" description="Body lateral acceleration (y left)">
      <Real unit="m/s2" start="0" min="-200" max="200"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="yawRate" valueReference="3" causality="input" variability="continuous" description="Yaw rate, positive turning left">
      <Real unit="rad/s" start="0" min="-10" max="10"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="delta_fl" valueReference="4" causality="input" variability="continuous" description="Road-wheel steering angle, front-left (positive to the left)">
      <Real unit="rad" start="0" min="-1.5" max="1.5"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="delta_fr" valueReference="5" causality="input" variability="continuous" description="Road-wheel steering angle, front-right (positive to the left)">
      <Real unit="rad" start="0" min="-1.5" max="1.5"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="delta_rl" valueReference="6" causality="input" variability="continuous" description="Road-wheel steering angle, rear-left (positive to the left)">
      <Real unit="rad" start="0" min="-1.5" max="1.5"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="delta_rr" valueReference="7" causality="input" variability="continuous" description="Road-wheel steering angle, rear-right (positive to the left)">
      <Real unit="rad" start="0" min="-1.5" max="1.5"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="omega_fl" valueReference="8" causality="input" variability="continuous" description="Wheel angular speed, front-left">
      <Real unit="rad/s" start="0" min="-100" max="1000"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="omega_fr" valueReference="9" causality="input" variability="continuous" description="Wheel angular speed, front-right">
      <Real unit="rad/s" start="0" min="-100" max="1000"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="omega_rl" valueReference="10" causality="input" variability="continuous" description="Wheel angular speed, rear-left">
      <Real unit="rad/s" start="0" min="-100" max="1000"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="omega_rr" valueReference="11" causality="input" variability="continuous" description="Wheel angular speed, rear-right">
      <Real unit="rad/s" start="0" min="-100" max="1000"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="torque_fl" valueReference="12" causality="input" variability="continuous" description="Drive plus brake torque at the front-left wheel (brake acts against rotation)">
      <Real unit="N.m" start="0" min="-20000" max="20000"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="torque_fr" valueReference="13" causality="input" variability="continuous" description="Drive plus brake torque at the front-right wheel (brake acts against rotation)">
      <Real unit="N.m" start="0" min="-20000" max="20000"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="torque_rl" valueReference="14" causality="input" variability="continuous" description="Drive plus brake torque at the rear-left wheel (brake acts against rotation)">
      <Real unit="N.m" start="0" min="-20000" max="20000"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="torque_rr" valueReference="15" causality="input" variability="continuous" description="Drive plus brake torque at the rear-right wheel (brake acts against rotation)">
      <Real unit="N.m" start="0" min="-20000" max="20000"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="vx_est" valueReference="100" causality="output" variability="continuous" description="Estimated longitudinal velocity of the centre of gravity">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="vy_est" valueReference="101" causality="output" variability="continuous" description="Estimated lateral velocity of the centre of gravity">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="mu_est" valueReference="102" causality="output" variability="continuous" description="Estimated tire-road friction coefficient">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="sideslip_est" valueReference="103" causality="output" variability="continuous" description="Estimated body side-slip angle atan2(vy_est, vx_est)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="Fx_est_fl" valueReference="104" causality="output" variability="continuous" description="Estimated longitudinal tire force, front-left (traction positive)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="Fx_est_fr" valueReference="105" causality="output" variability="continuous" description="Estimated longitudinal tire force, front-right (traction positive)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="Fx_est_rl" valueReference="106" causality="output" variability="continuous" description="Estimated longitudinal tire force, rear-left (traction positive)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="Fx_est_rr" valueReference="107" causality="output" variability="continuous" description="Estimated longitudinal tire force, rear-right (traction positive)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="Fy_est_fl" valueReference="108" causality="output" variability="continuous" description="Lateral tire force, front-left, from the tire model at the estimates">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="Fy_est_fr" valueReference="109" causality="output" variability="continuous" description="Lateral tire force, front-right, from the tire model at the estimates">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="Fy_est_rl" valueReference="110" causality="output" variability="continuous" description="Lateral tire force, rear-left, from the tire model at the estimates">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="Fy_est_rr" valueReference="111" causality="output" variability="continuous" description="Lateral tire force, rear-right, from the tire model at the estimates">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="mu_lower" valueReference="112" causality="output" variability="continuous" description="Lower end of the band that contains the true friction coefficient (95 %, allowing for the declared uncertainties of the car); never below the filtered sqrt(ax^2+ay^2)/g">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="mu_upper" valueReference="113" causality="output" variability="continuous" description="Upper end of the band that contains the true friction coefficient (95 %, allowing for the declared uncertainties of the car)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="excitation" valueReference="114" causality="output" variability="continuous" description="Excitation measure behind mu_informed: sensitivity of the lateral force to mu, normalized by the lateral force">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="mu_informed" valueReference="115" causality="output" variability="discrete" description="True while the data bound mu even for a car 3.5 declared sigmas off what it was told and the two sides' wheels do not read two roads (extended mode with uncertainties declared; on split mu see mu_est_left, mu_est_right), or, with every uncertainty 0, while the excitation suffices to update mu_est">
      <Boolean/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="heldInputs" valueReference="116" causality="output" variability="discrete" description="How many inputs are currently replaced by their last valid value (inputFaultMode = hold)">
      <Integer/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="observerMode" valueReference="200" causality="parameter" variability="fixed" description="Which observer runs: paper (eq 29-31 with the right-turn fix) or extended (axle-wise residuals, default)">
      <Enumeration declaredType="ObserverMode" start="2"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="m" valueReference="201" causality="parameter" variability="fixed" description="Vehicle mass">
      <Real unit="kg" start="1723"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="Iz" valueReference="202" causality="parameter" variability="fixed" description="Yaw moment of inertia (extended mode)">
      <Real unit="kg.m2" start="2800"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="lf" valueReference="203" causality="parameter" variability="fixed" description="Distance from the centre of gravity to the front axle">
      <Real unit="m" start="1.232"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="lr" valueReference="204" causality="parameter" variability="fixed" description="Distance from the centre of gravity to the rear axle">
      <Real unit="m" start="1.468"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="bf" valueReference="205" causality="parameter" variability="fixed" description="Front track width (Table 1 prints 1 m; a B-class car has about 1.5 m)">
      <Real unit="m" start="1.5"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="br" valueReference="206" causality="parameter" variability="fixed" description="Rear track width">
      <Real unit="m" start="1.5"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="Reff" valueReference="207" causality="parameter" variability="fixed" description="Effective tire rolling radius">
      <Real unit="m" start="0.353"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="Iw" valueReference="208" causality="parameter" variability="fixed" description="Wheel spin inertia">
      <Real unit="kg.m2" start="1.5"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="B" valueReference="209" causality="parameter" variability="fixed" description="Wheel bearing friction coefficient">
      <Real unit="N.m.s/rad" start="0.05"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="h" valueReference="210" causality="parameter" variability="fixed" description="Height of the centre of gravity">
      <Real unit="m" start="0.46"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="g" valueReference="211" causality="parameter" variability="fixed" description="Gravitational acceleration">
      <Real unit="m/s2" start="9.81" min="1" max="100"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="Cy" valueReference="212" causality="parameter" variability="fixed" description="Deprecated (use CyFront and CyRear): when greater than 0, the cornering stiffness of every tire, overriding CyFront and CyRear; 0 = unused">
      <Real unit="N/rad" start="0" min="0"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="k1" valueReference="213" causality="parameter" variability="fixed" description="Force observer gain k1 (square-root term; Theorem 1: k1 &gt; 2 sqrt(b1))">
      <Real unit="rad0.5/s1.5" start="300"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="k2" valueReference="214" causality="parameter" variability="fixed" description="Force observer gain k2 (linear term; Theorem 1: k2 &gt; sqrt(b2))">
      <Real unit="1/s" start="30"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="k3" valueReference="215" causality="parameter" variability="fixed" description="Force observer gain k3 (integral sign term; Theorem 1: k3 &gt; 0)">
      <Real unit="rad/s3" start="22000"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="k4" valueReference="216" causality="parameter" variability="fixed" description="Force observer gain k4 (integral linear term; Theorem 1: k4 &gt; 0)">
      <Real unit="1/s2" start="300"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="l1" valueReference="217" causality="parameter" variability="fixed" description="Gain of the wheel-speed correction of vx (eq 30)">
      <Real unit="1/s" start="2"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="l2" valueReference="218" causality="parameter" variability="fixed" description="Gain of the lateral-force residual on vy (eq 30)">
      <Real unit="1/kg" start="0.002"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="l3" valueReference="219" causality="parameter" variability="fixed" description="Gain of the lateral-force residual on mu (eq 30)">
      <Real unit="1/(N.s)" start="0.0001"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="mu_init" valueReference="220" causality="parameter" variability="fixed" description="Initial friction estimate">
      <Real unit="1" start="0.5"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="mu_min" valueReference="221" causality="parameter" variability="fixed" description="Lower bound of mu_est">
      <Real unit="1" start="0.05"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="mu_max" valueReference="222" causality="parameter" variability="fixed" description="Upper bound of mu_est">
      <Real unit="1" start="1.5"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="vx_min" valueReference="223" causality="parameter" variability="fixed" description="Speed below which the vy and mu updates freeze">
      <Real unit="m/s" start="3"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="internalStepSize" valueReference="224" causality="parameter" variability="fixed" description="The observer's own fixed integration step; fmi2DoStep sub-steps to it">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="excitationThreshold" valueReference="225" causality="parameter" variability="fixed" description="Excitation below which mu_est is held and mu_informed is false">
      <Real unit="1" start="0.03"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="yawAccelCutoff" valueReference="226" causality="parameter" variability="fixed" description="Cut-off frequency of the filtered yaw-acceleration derivative (extended mode)">
      <Real unit="Hz" start="5"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="muInitStd" valueReference="227" causality="parameter" variability="fixed" description="Standard deviation of the initial mu guess (initial covariance and band before information arrives)">
      <Real unit="1" start="0.5"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="ekfProcessNoise_vx" valueReference="240" causality="parameter" variability="fixed" description="EKF process noise density of vx (accelerometer error)">
      <Real unit="m2/s3" start="0.05"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="ekfProcessNoise_vy" valueReference="241" causality="parameter" variability="fixed" description="EKF process noise density of vy: how far the kinematic integration vy' = ay - r vx may drift (the default assumes an ay free of roll, bank and bias)">
      <Real unit="m2/s3" start="0.001"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="ekfProcessNoise_mu" valueReference="242" causality="parameter" variability="fixed" description="EKF process noise density of mu (how fast the road friction may change)">
      <Real unit="1/s" start="0.01"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="ekfProcessNoise_muInconsistent" valueReference="247" causality="parameter" variability="fixed" description="Extra mu process noise density per unit of excess inconsistency between the axle residuals (lets mu follow a road change)">
      <Real unit="1/s" start="0.02"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="ekfMeasNoise_vx" valueReference="243" causality="parameter" variability="fixed" description="EKF measurement noise density of the wheel-speed velocity">
      <Real unit="m2/s" start="0.01"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="ekfMeasNoise_Fy" valueReference="244" causality="parameter" variability="fixed" description="EKF measurement noise density floor of an axle lateral force">
      <Real unit="N2.s" start="100"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="tireModelErrorRel" valueReference="245" causality="parameter" variability="fixed" description="Relative tire-model error assumed for the axle lateral forces in the EKF measurement noise">
      <Real unit="1" start="0.02"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="bandTireModelErrorRel" valueReference="254" causality="parameter" variability="fixed" description="Relative tire-model error behind the width of the band [mu_lower, mu_upper] (5 %: measured against the Magic Formula plant)">
      <Real unit="1" start="0.05"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="accelFilterTau" valueReference="246" causality="parameter" variability="fixed" description="Time constant of the low-pass on |a| behind the physical bound mu &gt;= |a|/g">
      <Real unit="s" start="0.2"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="extendedEstimator" valueReference="252" causality="parameter" variability="fixed" description="The estimator of extended mode: an EKF on [vx, vy, mu] (default) or a damped Gauss-Newton law on (vy, mu)">
      <Enumeration declaredType="ExtendedEstimator" start="1"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="gnRate" valueReference="253" causality="parameter" variability="fixed" description="Rate of the Gauss-Newton law (extendedEstimator = gaussNewton)">
      <Real unit="1/s" start="3"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="inputFaultMode" valueReference="250" causality="parameter" variability="fixed" description="What an invalid input does: error (fmi2SetReal fails) or hold (the last valid value is used and counted in heldInputs)">
      <Enumeration declaredType="InputFaultMode" start="1"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="maxWheelAcceleration" valueReference="251" causality="parameter" variability="fixed" description="In hold mode, a wheel speed that changed faster than this since its last valid value is a sensor fault and is held">
      <Real unit="rad/s2" start="5000"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="useWheelSpeed_fl" valueReference="230" causality="parameter" variability="fixed" description="Whether the front-left wheel speed feeds the velocity correction (default: the non-driven front axle)">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="useWheelSpeed_fr" valueReference="231" causality="parameter" variability="fixed" description="Whether the front-right wheel speed feeds the velocity correction (default: the non-driven front axle)">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="useWheelSpeed_rl" valueReference="232" causality="parameter" variability="fixed" description="Whether the rear-left wheel speed feeds the velocity correction (default: the non-driven front axle)">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="useWheelSpeed_rr" valueReference="233" causality="parameter" variability="fixed" description="Whether the rear-right wheel speed feeds the velocity correction (default: the non-driven front axle)">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="ekfAyBiasInitStd" valueReference="255" causality="parameter" variability="fixed" description="Prior standard deviation of a constant lateral-accelerometer offset (sensor bias, or gravity from body roll or road bank); greater than 0 makes the offset a fourth EKF state, learned while driving straight and applied in turns; 0 (default) keeps the three-state filter">
      <Real unit="m/s2" start="0" min="0"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="ekfProcessNoise_ayBias" valueReference="256" causality="parameter" variability="fixed" description="Process noise density of the lateral-accelerometer offset (how fast it may drift), used when ekfAyBiasInitStd is greater than 0">
      <Real unit="m2/s5" start="0.0001" min="0"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="axOffsetInitStd" valueReference="280" causality="parameter" variability="fixed" description="Prior standard deviation of the longitudinal accelerometer's offset (its bias, and a road's grade: 0.78 m/s2 on 8 %), learned by a Kalman filter of its own from the selected wheels' speed while they roll without torque, nearly straight, and taken off ax where no wheel measures (braking, wheelspin); its doubt widens vx's there; at most g; 0 = not learned">
      <Real unit="m/s2" start="0.5" min="0"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="ay_bias_est" valueReference="117" causality="output" variability="continuous" description="Estimated constant offset of the lateral accelerometer (0 unless ekfAyBiasInitStd is greater than 0)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="ax_bias_est" valueReference="118" causality="output" variability="continuous" description="Learned offset of the longitudinal accelerometer (its bias and the road's grade), taken off ax (0 unless axOffsetInitStd is greater than 0 and the selected wheels have rolled without torque)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="tireCurve" valueReference="257" causality="parameter" variability="fixed" description="Normalized lateral force curve of the observer's tire model: the paper's eq 4 (default) or a Magic Formula fitted to the car's tires">
      <Enumeration declaredType="TireCurve" start="1"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="mfShape" valueReference="258" causality="parameter" variability="fixed" description="Magic Formula shape factor C of the lateral force (tireCurve = magicFormula; 1 &lt;= C &lt; 2)">
      <Real unit="1" start="1.3" min="1"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="mfCurvature" valueReference="259" causality="parameter" variability="fixed" description="Magic Formula curvature factor E of the lateral force (tireCurve = magicFormula; E &lt; 1)">
      <Real unit="1" start="-1"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="combinedSlipErrorWeight" valueReference="260" causality="parameter" variability="fixed" description="Weight of an axle's combined-slip error (friction-ellipse gap mu Fz - sqrt((mu Fz)^2 - Fx^2) of its tires, Fx from the force observer) in the extended-mode measurement noise and in the band; 0 ignores combined slip">
      <Real unit="1" start="1" min="0"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="ekfCyFactorInitStd" valueReference="261" causality="parameter" variability="fixed" description="Initial standard deviation of a factor on the cornering stiffness Cy that the extended-mode EKF estimates (the factor starts at 1); 0 keeps Cy as given">
      <Real unit="1" start="0" min="0"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="ekfProcessNoise_cyFactor" valueReference="262" causality="parameter" variability="fixed" description="Process noise density of the cornering-stiffness factor (how fast it may drift), used when ekfCyFactorInitStd is greater than 0">
      <Real unit="1/s" start="0.0001" min="0"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="cyFactor_est" valueReference="263" causality="output" variability="continuous" description="Estimated factor on the cornering stiffness Cy (1 unless ekfCyFactorInitStd is greater than 0)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 90 -->
    <ScalarVariable name="CyFront" valueReference="264" causality="parameter" variability="fixed" description="Cornering stiffness of each front tire at zero slip (Fy = Cy alpha for small slip angles)">
      <Real unit="N/rad" start="19350" min="0"/>
    </ScalarVariable>
    <!-- 91 -->
    <ScalarVariable name="CyRear" valueReference="265" causality="parameter" variability="fixed" description="Cornering stiffness of each rear tire at zero slip; real cars differ front to rear by 1.2-2x">
      <Real unit="N/rad" start="19350" min="0"/>
    </ScalarVariable>
    <!-- 92 -->
    <ScalarVariable name="uncertaintyCyFront" valueReference="266" causality="parameter" variability="fixed" description="How well CyFront is known: relative 1-sigma error that the extended-mode EKF considers without estimating it (a tire datasheet Cy holds to 10-20 % on the car); 0 = exact">
      <Real unit="1" start="0.1" min="0"/>
    </ScalarVariable>
    <!-- 93 -->
    <ScalarVariable name="uncertaintyCyRear" valueReference="267" causality="parameter" variability="fixed" description="How well CyRear is known: relative 1-sigma error, independent of the front's; 0 = exact">
      <Real unit="1" start="0.1" min="0"/>
    </ScalarVariable>
    <!-- 94 -->
    <ScalarVariable name="uncertaintyTireShape" valueReference="268" causality="parameter" variability="fixed" description="How well the Magic Formula's shape factor mfShape is known: relative 1-sigma error (no effect with the eq 4 curve, whose shape is fixed); 0 = exact">
      <Real unit="1" start="0.1" min="0"/>
    </ScalarVariable>
    <!-- 95 -->
    <ScalarVariable name="uncertaintyMass" valueReference="269" causality="parameter" variability="fixed" description="How well m is known: relative 1-sigma error (driver only to fully loaded is about 5 %); 0 = exact">
      <Real unit="1" start="0.05" min="0"/>
    </ScalarVariable>
    <!-- 96 -->
    <ScalarVariable name="uncertaintyYawInertia" valueReference="270" causality="parameter" variability="fixed" description="How well Iz is known: relative 1-sigma error (usually estimated, not measured); 0 = exact">
      <Real unit="1" start="0.1" min="0"/>
    </ScalarVariable>
    <!-- 97 -->
    <ScalarVariable name="uncertaintyCgPosition" valueReference="271" causality="parameter" variability="fixed" description="How well the longitudinal position of the centre of gravity (lf, lr) is known: 1-sigma error; 0 = exact">
      <Real unit="m" start="0.05" min="0"/>
    </ScalarVariable>
    <!-- 98 -->
    <ScalarVariable name="CyPeakLoadFactor" valueReference="272" causality="parameter" variability="fixed" description="Load, as a multiple of the static wheel load, at which a tire's cornering stiffness peaks (Pacejka p_Ky2; CyFront and CyRear hold at the static load, a loaded tire stiffens less than in proportion); 0 = Cy independent of the load">
      <Real unit="1" start="0" min="0"/>
    </ScalarVariable>
    <!-- 99 -->
    <ScalarVariable name="slipStiffnessPerLoad" valueReference="273" causality="parameter" variability="fixed" description="Longitudinal slip stiffness of each tire per unit load (dFx/dkappa / Fz at zero slip): the wheel speeds are corrected by the linear slip Fx / (slipStiffnessPerLoad Fz) before they measure vx">
      <Real unit="1" start="18" min="0"/>
    </ScalarVariable>
    <!-- 100 -->
    <ScalarVariable name="dragArea" valueReference="275" causality="parameter" variability="fixed" description="Drag coefficient times frontal area (Cd A): the air drag it gives (at 1.2 kg/m3) is taken off the measured acceleration before that bounds mu from below (mu_lower)">
      <Real unit="m2" start="0.7" min="0"/>
    </ScalarVariable>
    <!-- 101 -->
    <ScalarVariable name="rollingResistance" valueReference="276" causality="parameter" variability="fixed" description="Rolling resistance coefficient: an allowance, in g, taken off the measured acceleration before that bounds mu from below (rolling resistance decelerates without friction)">
      <Real unit="1" start="0.015" min="0"/>
    </ScalarVariable>
    <!-- 102 -->
    <ScalarVariable name="mfShapeX" valueReference="277" causality="parameter" variability="fixed" description="Shape factor C of the tires' longitudinal Magic Formula (Fx over the slip ratio; it peaks, then falls towards sin(C pi/2)), behind the longitudinal saturation bounds on mu; 1 &lt;= C &lt; 2">
      <Real unit="1" start="1.65" min="1"/>
    </ScalarVariable>
    <!-- 103 -->
    <ScalarVariable name="mfCurvatureX" valueReference="278" causality="parameter" variability="fixed" description="Curvature factor E of the tires' longitudinal Magic Formula; E &lt; 1">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- 104 -->
    <ScalarVariable name="uncertaintySlipStiffness" valueReference="279" causality="parameter" variability="fixed" description="How well slipStiffnessPerLoad is known: relative 1-sigma error (it varies with the tire, its pressure and wear, and the road's texture); widens the longitudinal saturation bounds; 0 = exact">
      <Real unit="1" start="0.2" min="0"/>
    </ScalarVariable>
    <!-- 105 -->
    <ScalarVariable name="vxWheelsUsed" valueReference="274" causality="output" variability="discrete" description="Wheels whose speed currently corrects vx_est, as bits 1 = fl, 2 = fr, 4 = rl, 8 = rr (of those selected by useWheelSpeed_*): a wheel counts while its force per load is below 0.5-0.8 of mu_lower and its slip agrees with its force as the other wheels do; 0 = vx_est follows the accelerometer alone (braking, wheelspin)">
      <Integer/>
    </ScalarVariable>
    <!-- 106 -->
    <ScalarVariable name="frictionLoadSensitivity" valueReference="281" causality="parameter" variability="fixed" description="Load sensitivity of each tire's peak friction (Pacejka p_Dy2 = p_Dx2): a tire at load Fz grips mu (1 + frictionLoadSensitivity (Fz - Fz0) / Fz0), Fz0 its static load, so mu_est is the road's friction at the static load; negative = degressive (passenger-car tires about -0.05 to -0.2); 0 = friction proportional to load">
      <Real unit="1" start="0" min="-0.9" max="0.9"/>
    </ScalarVariable>
    <!-- 107 -->
    <ScalarVariable name="uncertaintyFrictionLoadSensitivity" valueReference="282" causality="parameter" variability="fixed" description="How well frictionLoadSensitivity is known: absolute 1-sigma error (0.1 covers the passenger-car range around 0 at 2 sigma); 0 = exact">
      <Real unit="1" start="0.1" min="0"/>
    </ScalarVariable>
    <!-- 108 -->
    <ScalarVariable name="uncertaintyCyPeakLoadFactor" valueReference="283" causality="parameter" variability="fixed" description="How well CyPeakLoadFactor is known: relative 1-sigma error (how much an axle's stiffness drops under load transfer is rarely measured); widens the saturation bounds; 0 = exact">
      <Real unit="1" start="0.25" min="0"/>
    </ScalarVariable>
    <!-- 109 -->
    <ScalarVariable name="mu_est_left" valueReference="284" causality="output" variability="continuous" description="Friction under the left wheels (fl, rl), from their slip and force alone (extended mode with uncertainties declared): on split mu each side has its own road. Where the left wheels say nothing about it (rolling freely), mu_est">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 110 -->
    <ScalarVariable name="mu_lower_left" valueReference="285" causality="output" variability="continuous" description="Lower end of the band that contains the friction under the left wheels, from their own slip and force (95 %, the declared uncertainties allowed for); mu_min where they say nothing">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 111 -->
    <ScalarVariable name="mu_upper_left" valueReference="286" causality="output" variability="continuous" description="Upper end of the band that contains the friction under the left wheels, from their own slip and force; mu_max where they do not bound it">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 112 -->
    <ScalarVariable name="mu_est_right" valueReference="287" causality="output" variability="continuous" description="Friction under the right wheels (fr, rr), from their slip and force alone, as mu_est_left">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 113 -->
    <ScalarVariable name="mu_lower_right" valueReference="288" causality="output" variability="continuous" description="Lower end of the band that contains the friction under the right wheels, as mu_lower_left">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 114 -->
    <ScalarVariable name="mu_upper_right" valueReference="289" causality="output" variability="continuous" description="Upper end of the band that contains the friction under the right wheels, as mu_upper_left">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 115 -->
    <ScalarVariable name="relaxationLengthX" valueReference="290" causality="parameter" variability="fixed" description="Longitudinal relaxation length of the tires (the slip a tire's force follows lags the wheel's kinematic slip over this rolled distance; passenger-car tires 0.05-0.3 m, longer under more load): not modelled, its lag widens the wheels' saturation bounds on mu while their forces change; 0 = no lag">
      <Real unit="m" start="0.3" min="0"/>
    </ScalarVariable>
    <!-- 116 -->
    <ScalarVariable name="inputCutoff" valueReference="291" causality="parameter" variability="fixed" description="Input conditioning: cut-off of a second-order Butterworth low-pass on ax, ay and yawRate before the estimator reads them, so the body's vibration neither drives the estimates nor lifts the bound mu &gt;= |a|/g (the filter acts before the norm). Below the vibration band, above the car's motion: 10-20 Hz for a raw body IMU (vibration at 70-100 Hz); 0 = none (a cluster that filters itself)">
      <Real unit="Hz" start="0" min="0"/>
    </ScalarVariable>
    <!-- 117 -->
    <ScalarVariable name="rollGradient" valueReference="292" causality="parameter" variability="fixed" description="Input conditioning: the body's roll angle per g of lateral acceleration (rad per 9.81 m/s2; passenger cars 3-6 deg/g = 0.05-0.10): the gravity the roll puts into a body-mounted accelerometer's ay is taken out; 0 = the accelerometer stays level">
      <Real unit="rad" start="0" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- 118 -->
    <ScalarVariable name="pitchGradient" valueReference="293" causality="parameter" variability="fixed" description="Input conditioning: the body's pitch angle (nose down) per g of braking (rad per 9.81 m/s2; passenger cars about 1-3 deg/g): the gravity the pitch puts into ax is taken out; 0 = level">
      <Real unit="rad" start="0" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- 119 -->
    <ScalarVariable name="uncertaintyAx" valueReference="294" causality="parameter" variability="fixed" description="How well the longitudinal acceleration the observer integrates while no wheel measures vx is known: 1-sigma error (the accelerometer's offset left after calibration and learning, its drift, a levelling error of the pitch); vx's doubt in a stop grows by it each second, and the wheels' slip is read against that doubt; 0 = exact">
      <Real unit="m/s2" start="0.05" min="0"/>
    </ScalarVariable>
    <!-- 120 -->
    <ScalarVariable name="uncertaintyAy" valueReference="295" causality="parameter" variability="fixed" description="A lateral acceleration the observer's kinematics integrate that the accelerometer does not feel: 1-sigma size (gravity's cross component on a banked road, g sin(bank): 0.49 m/s2 on 5 %); considered as a constant, vy's covariance grows by its integral until the axle forces bound vy, and the saturation bounds doubt the slip angles by it; with ekfAyBiasInitStd &gt; 0 it is what a turn adds to the offset learned on the straight (a bend's superelevation); 0 = a level road">
      <Real unit="m/s2" start="0" min="0"/>
    </ScalarVariable>
    <!-- 121 -->
    <ScalarVariable name="ekfProcessNoise_axOffset" valueReference="296" causality="parameter" variability="fixed" description="Process noise density of the longitudinal accelerometer's offset (how fast a road's grade may change), used when axOffsetInitStd is greater than 0">
      <Real unit="m2/s5" start="0.0001" min="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="89"/>
      <Unknown index="105"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="89"/>
      <Unknown index="105"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
