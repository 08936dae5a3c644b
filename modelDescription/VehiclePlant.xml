<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="VehiclePlant"
  guid="@GUID@"
  description="Two-track vehicle (7 degrees of freedom) with Pacejka Magic Formula tires, load transfer, rear-wheel drive with a speed-holding driver, brakes, steering ratio and optional seeded sensor noise: the plant to test the VelocityFrictionObserver against"
  author="velocity-friction-observer contributors"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="velocity-friction-observer fmi2-build (VehiclePlant)"
  generationDateAndTime="2026-12-14T00:00:00Z"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="VehiclePlant"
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
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N/rad">
      <BaseUnit kg="1" m="1" s="-2" rad="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="N.m/s">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N.s">
      <BaseUnit kg="1" m="1" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors and discarded steps: invalid calls, arguments or values, and steps the model could not complete"/>
    <Category name="logEvents" description="State-machine transitions and FMU state operations"/>
    <Category name="logCalls" description="Every call of the FMI API (verbose)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="steeringWheelAngle" valueReference="1" causality="input" variability="continuous" description="Driver steering-wheel angle, positive steering left">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="mu_road" valueReference="2" causality="input" variability="continuous" description="Road friction coefficient under all four wheels (a master may step it); mu_road_left/mu_road_right override it per side">
      <Real unit="1" start="0.85" min="0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="mu_road_left" valueReference="5" causality="input" variability="continuous" description="Road friction under the left wheels, for a split-mu road; negative (the default) = mu_road">
      <Real unit="1" start="-1"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="mu_road_right" valueReference="6" causality="input" variability="continuous" description="Road friction under the right wheels, for a split-mu road; negative (the default) = mu_road">
      <Real unit="1" start="-1"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="speedSetpoint" valueReference="3" causality="input" variability="continuous" description="Set speed of the speed-holding driver controller">
      <Real unit="m/s" start="22.22222222222222"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="brakeTorqueCommand" valueReference="4" causality="input" variability="continuous" description="Extra brake torque on each wheel (0 = none)">
      <Real unit="N.m" start="0" min="0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="ax" valueReference="100" causality="output" variability="continuous" description="Measured body longitudinal acceleration vx' - r vy (noisy if noise is on)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="ay" valueReference="101" causality="output" variability="continuous" description="Measured body lateral acceleration vy' + r vx (noisy if noise is on)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="yawRate" valueReference="102" causality="output" variability="continuous" description="Measured yaw rate, positive turning left (noisy if noise is on)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="delta_fl" valueReference="103" causality="output" variability="continuous" description="Road-wheel steering angle, front-left">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="delta_fr" valueReference="104" causality="output" variability="continuous" description="Road-wheel steering angle, front-right">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="delta_rl" valueReference="105" causality="output" variability="continuous" description="Road-wheel steering angle, rear-left">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="delta_rr" valueReference="106" causality="output" variability="continuous" description="Road-wheel steering angle, rear-right">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="omega_fl" valueReference="107" causality="output" variability="continuous" description="Measured wheel angular speed, front-left (noisy if noise is on)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="omega_fr" valueReference="108" causality="output" variability="continuous" description="Measured wheel angular speed, front-right (noisy if noise is on)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="omega_rl" valueReference="109" causality="output" variability="continuous" description="Measured wheel angular speed, rear-left (noisy if noise is on)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="omega_rr" valueReference="110" causality="output" variability="continuous" description="Measured wheel angular speed, rear-right (noisy if noise is on)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="torque_fl" valueReference="111" causality="output" variability="continuous" description="Applied drive plus brake torque, front-left">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="torque_fr" valueReference="112" causality="output" variability="continuous" description="Applied drive plus brake torque, front-right">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="torque_rl" valueReference="113" causality="output" variability="continuous" description="Applied drive plus brake torque, rear-left">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="torque_rr" valueReference="114" causality="output" variability="continuous" description="Applied drive plus brake torque, rear-right">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="vx" valueReference="120" causality="output" variability="continuous" description="True longitudinal velocity of the centre of gravity">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="vy" valueReference="121" causality="output" variability="continuous" description="True lateral velocity of the centre of gravity">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="sideslip" valueReference="122" causality="output" variability="continuous" description="True body side-slip angle atan2(vy, vx)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="mu" valueReference="123" causality="output" variability="continuous" description="Road friction actually applied; on a split-mu road its mean over the four wheels weighted by their loads (the friction the whole car can use)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="mu_left" valueReference="144" causality="output" variability="continuous" description="Road friction applied under the left wheels">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="mu_right" valueReference="145" causality="output" variability="continuous" description="Road friction applied under the right wheels">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="Fx_fl" valueReference="124" causality="output" variability="continuous" description="True longitudinal tire force in the wheel frame, front-left (traction positive)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="Fx_fr" valueReference="125" causality="output" variability="continuous" description="True longitudinal tire force in the wheel frame, front-right (traction positive)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="Fx_rl" valueReference="126" causality="output" variability="continuous" description="True longitudinal tire force in the wheel frame, rear-left (traction positive)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="Fx_rr" valueReference="127" causality="output" variability="continuous" description="True longitudinal tire force in the wheel frame, rear-right (traction positive)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="Fy_fl" valueReference="128" causality="output" variability="continuous" description="True lateral tire force in the wheel frame, front-left (positive to the left)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="Fy_fr" valueReference="129" causality="output" variability="continuous" description="True lateral tire force in the wheel frame, front-right (positive to the left)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="Fy_rl" valueReference="130" causality="output" variability="continuous" description="True lateral tire force in the wheel frame, rear-left (positive to the left)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="Fy_rr" valueReference="131" causality="output" variability="continuous" description="True lateral tire force in the wheel frame, rear-right (positive to the left)">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="Fz_fl" valueReference="132" causality="output" variability="continuous" description="True normal load, front-left">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="Fz_fr" valueReference="133" causality="output" variability="continuous" description="True normal load, front-right">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="Fz_rl" valueReference="134" causality="output" variability="continuous" description="True normal load, rear-left">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="Fz_rr" valueReference="135" causality="output" variability="continuous" description="True normal load, rear-right">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="alpha_fl" valueReference="136" causality="output" variability="continuous" description="True slip angle, front-left">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="alpha_fr" valueReference="137" causality="output" variability="continuous" description="True slip angle, front-right">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="alpha_rl" valueReference="138" causality="output" variability="continuous" description="True slip angle, rear-left">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="alpha_rr" valueReference="139" causality="output" variability="continuous" description="True slip angle, rear-right">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="kappa_fl" valueReference="140" causality="output" variability="continuous" description="True longitudinal slip ratio, front-left">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="kappa_fr" valueReference="141" causality="output" variability="continuous" description="True longitudinal slip ratio, front-right">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="kappa_rl" valueReference="142" causality="output" variability="continuous" description="True longitudinal slip ratio, rear-left">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="kappa_rr" valueReference="143" causality="output" variability="continuous" description="True longitudinal slip ratio, rear-right">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="mass" valueReference="200" causality="parameter" variability="fixed" description="Vehicle mass">
      <Real unit="kg" start="1723"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="yawInertia" valueReference="201" causality="parameter" variability="fixed" description="Yaw moment of inertia about the vertical axis through the centre of gravity">
      <Real unit="kg.m2" start="2800"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="lf" valueReference="202" causality="parameter" variability="fixed" description="Distance from the centre of gravity to the front axle">
      <Real unit="m" start="1.232"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="lr" valueReference="203" causality="parameter" variability="fixed" description="Distance from the centre of gravity to the rear axle">
      <Real unit="m" start="1.468"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="trackFront" valueReference="204" causality="parameter" variability="fixed" description="Front track width (the paper prints 1 m)">
      <Real unit="m" start="1.5"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="trackRear" valueReference="205" causality="parameter" variability="fixed" description="Rear track width">
      <Real unit="m" start="1.5"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="cgHeight" valueReference="206" causality="parameter" variability="fixed" description="Height of the centre of gravity above the road">
      <Real unit="m" start="0.46"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="g" valueReference="207" causality="parameter" variability="fixed" description="Gravitational acceleration">
      <Real unit="m/s2" start="9.81" min="1" max="100"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="airDensity" valueReference="208" causality="parameter" variability="fixed" description="Air density for the aerodynamic drag">
      <Real unit="kg/m3" start="1.2"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="dragArea" valueReference="209" causality="parameter" variability="fixed" description="Drag coefficient times frontal area (0 disables drag)">
      <Real unit="m2" start="0.7"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="wheelRadius" valueReference="210" causality="parameter" variability="fixed" description="Effective rolling radius">
      <Real unit="m" start="0.353"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="wheelInertia" valueReference="211" causality="parameter" variability="fixed" description="Spin inertia of one wheel">
      <Real unit="kg.m2" start="1.5"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="bearingFriction" valueReference="212" causality="parameter" variability="fixed" description="Bearing friction B in Iw omega' = T - Reff Fx - B omega">
      <Real unit="N.m.s/rad" start="0.05"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="steeringRatio" valueReference="213" causality="parameter" variability="fixed" description="Steering-wheel angle divided by road-wheel angle">
      <Real unit="1" start="16"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="ackermannFraction" valueReference="214" causality="parameter" variability="fixed" description="0 = parallel steering, 1 = full Ackermann geometry">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="maxRoadWheelAngle" valueReference="215" causality="parameter" variability="fixed" description="Steering rack end stop: the road-wheel angle is limited to +- this">
      <Real unit="rad" start="0.7"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="corneringStiffnessFront" valueReference="216" causality="parameter" variability="fixed" description="Front tire cornering stiffness at zero slip and the front static wheel load">
      <Real unit="N/rad" start="19350"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="corneringStiffnessRear" valueReference="217" causality="parameter" variability="fixed" description="Rear tire cornering stiffness at zero slip and the rear static wheel load">
      <Real unit="N/rad" start="19350"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="corneringStiffnessPeakLoadFactor" valueReference="218" causality="parameter" variability="fixed" description="Load, as a multiple of the static wheel load, at which the cornering stiffness peaks (Pacejka p_Ky2, &gt;= 0.5)">
      <Real unit="1" start="2" min="0.5"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="slipStiffnessPerLoad" valueReference="219" causality="parameter" variability="fixed" description="Longitudinal slip stiffness dFx/dkappa at zero slip divided by the wheel load">
      <Real unit="1" start="18"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="mfShapeX" valueReference="220" causality="parameter" variability="fixed" description="Magic Formula shape factor C of the longitudinal force">
      <Real unit="1" start="1.65"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="mfCurvatureX" valueReference="221" causality="parameter" variability="fixed" description="Magic Formula curvature factor E of the longitudinal force">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="mfShapeY" valueReference="222" causality="parameter" variability="fixed" description="Magic Formula shape factor C of the lateral force">
      <Real unit="1" start="1.3"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="mfCurvatureY" valueReference="223" causality="parameter" variability="fixed" description="Magic Formula curvature factor E of the lateral force">
      <Real unit="1" start="-1"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="frictionLoadSensitivity" valueReference="224" causality="parameter" variability="fixed" description="Load sensitivity of the peak friction (Pacejka p_Dx2 = p_Dy2), negative = degressive">
      <Real unit="1" start="-0.1"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="relaxationLengthX" valueReference="225" causality="parameter" variability="fixed" description="Longitudinal relaxation length of the slip ratio">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="relaxationLengthY" valueReference="226" causality="parameter" variability="fixed" description="Lateral relaxation length of the slip angle">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="lowSpeedDamping" valueReference="227" causality="parameter" variability="fixed" description="Time constant of the low-speed slip damping (0 disables it)">
      <Real unit="s" start="0.04"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="lowSpeedThreshold" valueReference="228" causality="parameter" variability="fixed" description="Speed below which the low-speed slip damping acts">
      <Real unit="m/s" start="3"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="maxDriveTorque" valueReference="229" causality="parameter" variability="fixed" description="Largest total drive torque at the rear axle (open differential)">
      <Real unit="N.m" start="600"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="driverKp" valueReference="230" causality="parameter" variability="fixed" description="Proportional gain of the speed-holding driver: total torque per speed error">
      <Real unit="N.s" start="400"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="driverKi" valueReference="231" causality="parameter" variability="fixed" description="Integral gain of the speed-holding driver: total torque per integrated speed error">
      <Real unit="N" start="100"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="driverMaxBrakeTorque" valueReference="232" causality="parameter" variability="fixed" description="Largest total brake torque the driver applies when too fast (0 = throttle only)">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="brakeBalanceFront" valueReference="233" causality="parameter" variability="fixed" description="Share of the brake torque on the front axle">
      <Real unit="1" start="0.6"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="brakeSmoothing" valueReference="234" causality="parameter" variability="fixed" description="Wheel speed over which a brake torque builds up, so a brake holds a wheel at standstill without chattering">
      <Real unit="rad/s" start="0.1"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="noisePeakFraction" valueReference="235" causality="parameter" variability="fixed" description="Uniform white noise peak as a fraction of the value on ax, ay and the wheel speeds (scenario 5.5: 0.03; 0 = off)">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="noiseAccelPeak" valueReference="236" causality="parameter" variability="fixed" description="Additional absolute uniform noise peak on ax and ay">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="noiseYawRatePeak" valueReference="237" causality="parameter" variability="fixed" description="Absolute uniform noise peak on the yaw rate">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="noiseOmegaPeak" valueReference="238" causality="parameter" variability="fixed" description="Additional absolute uniform noise peak on the wheel speeds">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="initialSpeed" valueReference="239" causality="parameter" variability="fixed" description="Initial forward speed; the wheels start rolling freely">
      <Real unit="m/s" start="22.22222222222222"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="internalStepSize" valueReference="240" causality="parameter" variability="fixed" description="Fixed internal RK4 step; fmi2DoStep sub-steps to it">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="differentialLockRatio" valueReference="241" causality="parameter" variability="fixed" description="Locking ratio of the rear limited-slip differential: the share of the drive torque its clutch can move from the faster to the slower rear wheel (0 = open differential)">
      <Real unit="1" start="0" min="0" max="0.95"/>
    </ScalarVariable>
    <!-- 90 -->
    <ScalarVariable name="loadTransferTimeConstant" valueReference="242" causality="parameter" variability="fixed" description="Time constant of the first-order lag through which the wheel loads follow the body accelerations (the default 5 ms only breaks the algebraic loop; larger values mimic a suspension); 0 = exactly quasi-static load transfer, solved as an algebraic loop (about 2x the cost)">
      <Real unit="s" start="0.005" min="0" max="1"/>
    </ScalarVariable>
    <!-- 91 -->
    <ScalarVariable name="sensorBiasAx" valueReference="243" causality="parameter" variability="fixed" description="Constant offset on the ax signal (uncalibrated sensor, or gravity from pitch or grade); 0 = none">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 92 -->
    <ScalarVariable name="sensorBiasAy" valueReference="244" causality="parameter" variability="fixed" description="Constant offset on the ay signal (uncalibrated sensor, or gravity from body roll or road bank); 0 = none">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 93 -->
    <ScalarVariable name="sensorBiasYawRate" valueReference="245" causality="parameter" variability="fixed" description="Constant offset on the yaw-rate signal; 0 = none">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 94 -->
    <ScalarVariable name="noiseSeed" valueReference="260" causality="parameter" variability="fixed" description="Seed of the sensor-noise generator: the same seed gives the same run bit for bit">
      <Integer start="0" min="0"/>
    </ScalarVariable>
    <!-- 95 -->
    <ScalarVariable name="absSlipOverPeak" valueReference="246" causality="parameter" variability="fixed" description="Anti-lock braking: each wheel's braking slip is held at this multiple of its tire's peak slip on the current road (1.1 = just past the peak; an ideal slip controller, no hydraulics); 0 = no ABS">
      <Real unit="1" start="0" min="0"/>
    </ScalarVariable>
    <!-- 96 -->
    <ScalarVariable name="absMinSpeed" valueReference="247" causality="parameter" variability="fixed" description="Below this wheel speed the anti-lock controller lets the brakes lock, as production systems do near standstill">
      <Real unit="m/s" start="2" min="0"/>
    </ScalarVariable>
    <!-- 97 -->
    <ScalarVariable name="tractionSlipOverPeak" valueReference="248" causality="parameter" variability="fixed" description="Traction control: each driven wheel's drive slip (omega Reff - v) / max(|v|, absMinSpeed) is held at this multiple of its tire's peak slip on its road (1.1 = just past the peak; an ideal slip controller that takes drive torque off the wheel); 0 = none">
      <Real unit="1" start="0" min="0"/>
    </ScalarVariable>
    <!-- 98 -->
    <ScalarVariable name="absCycleTime" valueReference="249" causality="parameter" variability="fixed" description="0: the anti-lock controller holds each wheel's slip (ideal); > 0: it cycles as a production ABS does, each wheel's brake pressure rising over this time while the slip is below the target less a quarter, falling five times faster once it is past the target plus a quarter, and holding between">
      <Real unit="s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 99 -->
    <ScalarVariable name="roadBank" valueReference="7" causality="input" variability="continuous" description="Road bank under the car, positive raising the left edge (ISO 8855's roll sense), so gravity pulls the car to the right; at most 0.35 rad either way (5 % cross slope: 0.05 rad)">
      <Real unit="rad" start="0" min="-0.35" max="0.35"/>
    </ScalarVariable>
    <!-- 100 -->
    <ScalarVariable name="roadGrade" valueReference="8" causality="input" variability="continuous" description="Road grade along the car's heading, positive climbing; at most 0.35 rad either way (an 8 % downhill: -0.0798 rad)">
      <Real unit="rad" start="0" min="-0.35" max="0.35"/>
    </ScalarVariable>
    <!-- 101 -->
    <ScalarVariable name="ax_true" valueReference="146" causality="output" variability="continuous" description="Truth: the specific force at the CG along the road (tire and drag forces over the mass), what ax reads without the sensor model; on a grade vx' - r vy differs from it by gravity">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 102 -->
    <ScalarVariable name="ay_true" valueReference="147" causality="output" variability="continuous" description="Truth: the specific force at the CG across the road, what ay reads without the sensor model">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 103 -->
    <ScalarVariable name="roll" valueReference="148" causality="output" variability="continuous" description="Truth: the body's roll relative to the road, positive with the right side down (outward in a left turn); 0 without rollGradient">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 104 -->
    <ScalarVariable name="pitch" valueReference="149" causality="output" variability="continuous" description="Truth: the body's pitch relative to the road, positive nose down (under braking); 0 without pitchGradient">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 105 -->
    <ScalarVariable name="rollGradient" valueReference="261" causality="parameter" variability="fixed" description="Sensor model: body roll angle per g of lateral acceleration (rad per 9.81 m/s2 of ay; passenger cars 3-6 deg/g, OptimumG; the raw-IMU preset 4 deg/g = 0.0698); its gravity component enters the measured ay">
      <Real unit="rad" start="0" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- 106 -->
    <ScalarVariable name="pitchGradient" valueReference="262" causality="parameter" variability="fixed" description="Sensor model: body pitch angle (nose down) per g of braking (rad per 9.81 m/s2 of -ax; the raw-IMU preset 2 deg/g = 0.0349); its gravity component enters the measured ax">
      <Real unit="rad" start="0" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- 107 -->
    <ScalarVariable name="rollTimeConstant" valueReference="263" causality="parameter" variability="fixed" description="Sensor model: time constant of the roll's first-order lag behind its quasi-static value (a car's roll mode is at 1-2 Hz); 0 = quasi-static">
      <Real unit="s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 108 -->
    <ScalarVariable name="pitchTimeConstant" valueReference="264" causality="parameter" variability="fixed" description="Sensor model: time constant of the pitch's first-order lag; 0 = quasi-static">
      <Real unit="s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 109 -->
    <ScalarVariable name="vibrationAx" valueReference="265" causality="parameter" variability="fixed" description="Sensor model: standard deviation of the band-limited vibration on ax (track logs of a road car: 0.17-0.35 m/s2 above 5 Hz)">
      <Real unit="m/s2" start="0" min="0"/>
    </ScalarVariable>
    <!-- 110 -->
    <ScalarVariable name="vibrationAy" valueReference="266" causality="parameter" variability="fixed" description="Sensor model: standard deviation of the band-limited vibration on ay (track logs: 4.0-4.3 m/s2 above 5 Hz, most of it at 70-100 Hz)">
      <Real unit="m/s2" start="0" min="0"/>
    </ScalarVariable>
    <!-- 111 -->
    <ScalarVariable name="vibrationYawRate" valueReference="267" causality="parameter" variability="fixed" description="Sensor model: standard deviation of the band-limited vibration on the yaw rate (track logs: 0.007 rad/s)">
      <Real unit="rad/s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 112 -->
    <ScalarVariable name="vibrationBandLow" valueReference="268" causality="parameter" variability="fixed" description="Sensor model: lower edge of the vibration band (a second-order band-pass of white noise, sampled at the communication step: a band above its Nyquist frequency aliases)">
      <Real unit="Hz" start="70" min="0"/>
    </ScalarVariable>
    <!-- 113 -->
    <ScalarVariable name="vibrationBandHigh" valueReference="269" causality="parameter" variability="fixed" description="Sensor model: upper edge of the vibration band (above vibrationBandLow)">
      <Real unit="Hz" start="100" min="0"/>
    </ScalarVariable>
    <!-- 114 -->
    <ScalarVariable name="biasDriftAx" valueReference="270" causality="parameter" variability="fixed" description="Sensor model: stationary standard deviation of the slowly drifting ax bias (a first-order Gauss-Markov process from 0 at the start); Murata SCH16T: +-7 mg over temperature">
      <Real unit="m/s2" start="0" min="0"/>
    </ScalarVariable>
    <!-- 115 -->
    <ScalarVariable name="biasDriftAy" valueReference="271" causality="parameter" variability="fixed" description="Sensor model: stationary standard deviation of the drifting ay bias">
      <Real unit="m/s2" start="0" min="0"/>
    </ScalarVariable>
    <!-- 116 -->
    <ScalarVariable name="biasDriftYawRate" valueReference="272" causality="parameter" variability="fixed" description="Sensor model: stationary standard deviation of the drifting yaw-rate bias; Murata SCH16T: +-0.2 deg/s over temperature">
      <Real unit="rad/s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 117 -->
    <ScalarVariable name="biasDriftTimeConstant" valueReference="273" causality="parameter" variability="fixed" description="Sensor model: correlation time of the bias drift">
      <Real unit="s" start="100" min="0"/>
    </ScalarVariable>
    <!-- 118 -->
    <ScalarVariable name="driveTorqueGain" valueReference="274" causality="parameter" variability="fixed" description="Sensor model: the engine's torque estimate over the true drive torque (1 = exact; GM's powertrain interface allows +-10 % above 50 N.m)">
      <Real unit="1" start="1" min="0" max="2"/>
    </ScalarVariable>
    <!-- 119 -->
    <ScalarVariable name="driveTorqueLag" valueReference="275" causality="parameter" variability="fixed" description="Sensor model: time constant of the drive-torque estimate's lag (GM's powertrain interface: 30 ms data delay)">
      <Real unit="s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 120 -->
    <ScalarVariable name="brakeTorqueGain" valueReference="276" causality="parameter" variability="fixed" description="Sensor model: the brake torque from the brake pressure over the true brake torque (1 = exact; pad friction varies by about 15 %)">
      <Real unit="1" start="1" min="0" max="2"/>
    </ScalarVariable>
    <!-- 121 -->
    <ScalarVariable name="brakeTorqueLag" valueReference="277" causality="parameter" variability="fixed" description="Sensor model: time constant of the brake-torque estimate's lag">
      <Real unit="s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 122 -->
    <ScalarVariable name="wheelEdgeResolution" valueReference="279" causality="parameter" variability="fixed" description="Sensor model: tick of the ECU's timer that timestamps the tone wheels' edges; 0 = exact edge times">
      <Real unit="s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 123 -->
    <ScalarVariable name="imuPeriod" valueReference="280" causality="parameter" variability="fixed" description="Bus: frame period of ax, ay and the yaw rate (Hyundai's ESP12 message: 10 ms); 0 = every step">
      <Real unit="s" start="0" min="0" max="1"/>
    </ScalarVariable>
    <!-- 124 -->
    <ScalarVariable name="imuLatency" valueReference="281" causality="parameter" variability="fixed" description="Bus: delay from sampling to delivery of the inertial frame (at most 6 periods; needs a period)">
      <Real unit="s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 125 -->
    <ScalarVariable name="steeringPeriod" valueReference="282" causality="parameter" variability="fixed" description="Bus: frame period of the road-wheel angles; 0 = every step">
      <Real unit="s" start="0" min="0" max="1"/>
    </ScalarVariable>
    <!-- 126 -->
    <ScalarVariable name="steeringLatency" valueReference="283" causality="parameter" variability="fixed" description="Bus: delay of the road-wheel angles' frame">
      <Real unit="s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 127 -->
    <ScalarVariable name="torquePeriod" valueReference="284" causality="parameter" variability="fixed" description="Bus: frame period of the wheel torques; 0 = every step">
      <Real unit="s" start="0" min="0" max="1"/>
    </ScalarVariable>
    <!-- 128 -->
    <ScalarVariable name="torqueLatency" valueReference="285" causality="parameter" variability="fixed" description="Bus: delay of the wheel torques' frame">
      <Real unit="s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 129 -->
    <ScalarVariable name="wheelSpeedPeriod" valueReference="286" causality="parameter" variability="fixed" description="Bus: frame period of the wheel speeds, also the tone wheels' measurement period (Hyundai's WHL_SPD11: 20 ms; ESC loops 7-10 ms); 0 = every step">
      <Real unit="s" start="0" min="0" max="1"/>
    </ScalarVariable>
    <!-- 130 -->
    <ScalarVariable name="wheelSpeedLatency" valueReference="287" causality="parameter" variability="fixed" description="Bus: delay of the wheel speeds' frame">
      <Real unit="s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 131 -->
    <ScalarVariable name="wheelTeeth" valueReference="278" causality="parameter" variability="fixed" description="Sensor model: teeth of each tone wheel (48 is common; Hyundai uses 44); the ECU counts edges and times them once per wheelSpeedPeriod; 0 = the wheel speed is read exactly">
      <Integer start="0" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 132 -->
    <ScalarVariable name="absPiProportionalGain" valueReference="288" causality="parameter" variability="fixed" description="> 0: the anti-lock controller is a PI on each wheel's braking slip s, holding it at absSlipOverPeak times the tire's peak slip without release cycles: T = clamp(I + Kp e, 0, Tmax), dI/dt = Ki e, e = target - s, I clamped to [0, Tmax], Tmax the pedal's torque or absPiTorqueLimit, whichever is less; this is Kp, the torque per unit of slip (3000 N.m: 300 N.m at 0.1 slip). 0 with absPiIntegralGain 0 = another controller; exclusive with absCycleTime">
      <Real unit="N.m" start="0" min="0"/>
    </ScalarVariable>
    <!-- 133 -->
    <ScalarVariable name="absPiIntegralGain" valueReference="289" causality="parameter" variability="fixed" description="The PI anti-lock controller's Ki: the integral's rate per unit of slip error (40000 N.m/s: 4000 N.m/s at 0.1 slip)">
      <Real unit="N.m/s" start="0" min="0"/>
    </ScalarVariable>
    <!-- 134 -->
    <ScalarVariable name="absPiTorqueLimit" valueReference="290" causality="parameter" variability="fixed" description="The PI anti-lock controller's largest brake torque per wheel">
      <Real unit="N.m" start="4000" min="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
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
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
