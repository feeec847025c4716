<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="KubirArm" instantiationToken="{5ca95317-e604-1f58-fb7c-7148aa9dfa30}" description="One KUBIR-2 arm of G.-W. Lim, &quot;Two Arms Design and Dynamic Analysis of Biped Walking Robot&quot;, M.S. thesis, Korea Maritime University, 2007: position servos through motor, reduction, ball screw and slider-crank (eq. 3.8), rigid-body dynamics on the moving shoulder, load torque (eq. 4.5), servo error (Table 5.5), gripper deflection (Table 5.3), shoulder reaction wrench." author="biped-cosim contributors" version="0.1.0" copyright="Copyright (c) 2026 biped-cosim contributors" license="MIT OR Apache-2.0" generationTool="biped-cosim 0.1.0" generationDateAndTime="2026-12-21T00:00:00Z" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="KubirArm" canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="0.001"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="N.mm" factor="0.001"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="pulse">
      <BaseUnit/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: misuse of the API, invalid values, failed initialisation"/>
    <Category name="logStatusWarning" description="Warnings: questionable values that the FMU accepts"/>
    <Category name="logStatusDiscard" description="Steps that could not complete (Discard)"/>
    <Category name="logStatusFatal" description="Fatal errors: internal failures (caught panics)"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logEvents" description="Initialisation and step diagnostics (sub-step count)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" tolerance="0.000001" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="q0" valueReference="1" description="Initial joint angles (DH θ of Lim (2007), Table 3.1; default: the load-test posture of its ch. 5); per joint ranges [-90, 90], [-60, 60], [-15, 90], [40, 140], [-180, 180] deg (data/kubir2.toml link[*].q_range_deg)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0 0 0 1.5707963267948966 0">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="q_set" valueReference="6" description="Joint set-points; per joint ranges [-90, 90], [-60, 60], [-15, 90], [40, 140], [-180, 180] deg (data/kubir2.toml link[*].q_range_deg) (a doStep with a set-point beyond its range is discarded, the message names value and limit)" causality="input" variability="continuous" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0 0 0 1.5707963267948966 0">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="base.acc.x" valueReference="11" description="Linear acceleration of the shoulder (arm base, without gravity), x in the arm base frame (from BipedGait)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="base.acc.y" valueReference="12" description="Linear acceleration of the shoulder (arm base, without gravity), y in the arm base frame (from BipedGait)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="base.acc.z" valueReference="13" description="Linear acceleration of the shoulder (arm base, without gravity), z in the arm base frame (from BipedGait)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="base.omega.x" valueReference="14" description="Angular velocity of the arm base, x in the arm base frame (from BipedGait)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="base.omega.y" valueReference="15" description="Angular velocity of the arm base, y in the arm base frame (from BipedGait)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="base.omega.z" valueReference="16" description="Angular velocity of the arm base, z in the arm base frame (from BipedGait)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="base.alpha.x" valueReference="17" description="Angular acceleration of the arm base, x in the arm base frame (from BipedGait)" causality="input" variability="continuous" unit="rad/s2" displayUnit="deg/s2" start="0"/>
    <Float64 name="base.alpha.y" valueReference="18" description="Angular acceleration of the arm base, y in the arm base frame (from BipedGait)" causality="input" variability="continuous" unit="rad/s2" displayUnit="deg/s2" start="0"/>
    <Float64 name="base.alpha.z" valueReference="19" description="Angular acceleration of the arm base, z in the arm base frame (from BipedGait)" causality="input" variability="continuous" unit="rad/s2" displayUnit="deg/s2" start="0"/>
    <Float64 name="payload.mass" valueReference="20" description="Payload mass held at the gripper centre" causality="input" variability="continuous" unit="kg" min="0" max="50" start="0"/>
    <Float64 name="q" valueReference="21" description="Joint angles (DH θ of Lim (2007), Table 3.1); no declared range: the servo error can carry a joint a little past a set-point at the end of its range [-90, 90], [-60, 60], [-15, 90], [40, 140], [-180, 180] deg (data/kubir2.toml link[*].q_range_deg)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="qd" valueReference="26" description="Joint rates" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="joint_torque" valueReference="31" description="Torques the drives apply at the joints; no declared range: a drive may exceed its rated continuous torque (torque_ratio &gt; 1 is an overload, not an error)" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="torque_ratio" valueReference="36" description="Motor torque of each joint over its rated continuous torque (screw joints: Table 4.1; direct drives: data/kubir2.toml, chosen)" causality="output" variability="continuous" initial="calculated" unit="1">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="ballscrew.shoulder.stroke" valueReference="41" description="Ball-screw stroke of the shoulder slider-crank (eq. 3.8); range: the screw travel 0.14 .. 0.26 m of data/kubir2.toml (chosen; a step that would leave it is discarded)" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm" min="0.14" max="0.26"/>
    <Float64 name="ballscrew.elbow.stroke" valueReference="42" description="Ball-screw stroke of the elbow slider-crank (eq. 3.8); range: the screw travel 0.095 .. 0.235 m of data/kubir2.toml (chosen; a step that would leave it is discarded)" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm" min="0.095" max="0.235"/>
    <Float64 name="ballscrew.wrist.stroke" valueReference="43" description="Ball-screw stroke of the wrist slider-crank (eq. 3.8); range: the screw travel 0.07 .. 0.13 m of data/kubir2.toml (chosen; a step that would leave it is discarded)" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm" min="0.07" max="0.13"/>
    <Float64 name="ballscrew.shoulder.force" valueReference="44" description="Axial force of the shoulder ball screw" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="ballscrew.elbow.force" valueReference="45" description="Axial force of the elbow ball screw" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="ballscrew.wrist.force" valueReference="46" description="Axial force of the wrist ball screw" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="ballscrew.shoulder.motor_torque" valueReference="47" description="Motor torque driving the shoulder ball screw (eq. 4.5)" causality="output" variability="continuous" initial="calculated" unit="N.m" displayUnit="N.mm"/>
    <Float64 name="ballscrew.elbow.motor_torque" valueReference="48" description="Motor torque driving the elbow ball screw (eq. 4.5)" causality="output" variability="continuous" initial="calculated" unit="N.m" displayUnit="N.mm"/>
    <Float64 name="ballscrew.wrist.motor_torque" valueReference="49" description="Motor torque driving the wrist ball screw (eq. 4.5)" causality="output" variability="continuous" initial="calculated" unit="N.m" displayUnit="N.mm"/>
    <Float64 name="ballscrew.shoulder.servo_error" valueReference="50" description="Servo error of the shoulder motor in encoder pulses (set-point minus actual, Table 5.5)" causality="output" variability="continuous" initial="calculated" unit="pulse"/>
    <Float64 name="ballscrew.elbow.servo_error" valueReference="51" description="Servo error of the elbow motor in encoder pulses (set-point minus actual, Table 5.5)" causality="output" variability="continuous" initial="calculated" unit="pulse"/>
    <Float64 name="ballscrew.wrist.servo_error" valueReference="52" description="Servo error of the wrist motor in encoder pulses (set-point minus actual, Table 5.5)" causality="output" variability="continuous" initial="calculated" unit="pulse"/>
    <Float64 name="gripper.rigid.x" valueReference="53" description="Gripper centre of the rigid arm, x in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="gripper.rigid.y" valueReference="54" description="Gripper centre of the rigid arm, y in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="gripper.rigid.z" valueReference="55" description="Gripper centre of the rigid arm, z in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="gripper.deflection.x" valueReference="56" description="Structural deflection of the gripper centre, x in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="gripper.deflection.y" valueReference="57" description="Structural deflection of the gripper centre, y in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="gripper.deflection.z" valueReference="58" description="Structural deflection of the gripper centre, z in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="gripper.total.x" valueReference="59" description="Gripper centre with structural deflection, x in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="gripper.total.y" valueReference="60" description="Gripper centre with structural deflection, y in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="gripper.total.z" valueReference="61" description="Gripper centre with structural deflection, z in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="shoulder.force.x" valueReference="62" description="Force the arm exerts on the trunk at the shoulder, x in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="shoulder.force.y" valueReference="63" description="Force the arm exerts on the trunk at the shoulder, y in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="shoulder.force.z" valueReference="64" description="Force the arm exerts on the trunk at the shoulder, z in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="shoulder.moment.x" valueReference="65" description="Moment the arm exerts on the trunk about the shoulder, x in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="shoulder.moment.y" valueReference="66" description="Moment the arm exerts on the trunk about the shoulder, y in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="shoulder.moment.z" valueReference="67" description="Moment the arm exerts on the trunk about the shoulder, z in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Boolean name="start_at_rest" valueReference="68" description="Start at rest in static equilibrium: the joint angles at which the servo loops hold the set-points q_set against gravity, the payload and the base acceleration (q0 is Newton's first guess), found when initialisation ends and again at the start of the first doStep with the inputs the master has connected by then, so a system starts without a transient. false: start at q0 with zero servo error (the arm then sags into its load)" causality="parameter" variability="fixed" initial="exact" start="true"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="21" dependencies="" dependenciesKind=""/>
    <Output valueReference="26" dependencies="" dependenciesKind=""/>
    <Output valueReference="31" dependencies="6 20" dependenciesKind="dependent dependent"/>
    <Output valueReference="36" dependencies="6 20" dependenciesKind="dependent dependent"/>
    <Output valueReference="41" dependencies="" dependenciesKind=""/>
    <Output valueReference="42" dependencies="" dependenciesKind=""/>
    <Output valueReference="43" dependencies="" dependenciesKind=""/>
    <Output valueReference="44" dependencies="6 20" dependenciesKind="dependent dependent"/>
    <Output valueReference="45" dependencies="6 20" dependenciesKind="dependent dependent"/>
    <Output valueReference="46" dependencies="6 20" dependenciesKind="dependent dependent"/>
    <Output valueReference="47" dependencies="6 20" dependenciesKind="dependent dependent"/>
    <Output valueReference="48" dependencies="6 20" dependenciesKind="dependent dependent"/>
    <Output valueReference="49" dependencies="6 20" dependenciesKind="dependent dependent"/>
    <Output valueReference="50" dependencies="6" dependenciesKind="dependent"/>
    <Output valueReference="51" dependencies="6" dependenciesKind="dependent"/>
    <Output valueReference="52" dependencies="6" dependenciesKind="dependent"/>
    <Output valueReference="53" dependencies="" dependenciesKind=""/>
    <Output valueReference="54" dependencies="" dependenciesKind=""/>
    <Output valueReference="55" dependencies="" dependenciesKind=""/>
    <Output valueReference="56" dependencies="11 12 13 20" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="57" dependencies="11 12 13 20" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="58" dependencies="11 12 13 20" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="59" dependencies="11 12 13 20" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="60" dependencies="11 12 13 20" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="61" dependencies="11 12 13 20" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="62" dependencies="6 11 12 13 14 15 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="63" dependencies="6 11 12 13 14 15 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="64" dependencies="6 11 12 13 14 15 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="65" dependencies="6 11 12 13 14 15 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="66" dependencies="6 11 12 13 14 15 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="67" dependencies="6 11 12 13 14 15 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
    <InitialUnknown valueReference="45"/>
    <InitialUnknown valueReference="46"/>
    <InitialUnknown valueReference="47"/>
    <InitialUnknown valueReference="48"/>
    <InitialUnknown valueReference="49"/>
    <InitialUnknown valueReference="50"/>
    <InitialUnknown valueReference="51"/>
    <InitialUnknown valueReference="52"/>
    <InitialUnknown valueReference="53"/>
    <InitialUnknown valueReference="54"/>
    <InitialUnknown valueReference="55"/>
    <InitialUnknown valueReference="56"/>
    <InitialUnknown valueReference="57"/>
    <InitialUnknown valueReference="58"/>
    <InitialUnknown valueReference="59"/>
    <InitialUnknown valueReference="60"/>
    <InitialUnknown valueReference="61"/>
    <InitialUnknown valueReference="62"/>
    <InitialUnknown valueReference="63"/>
    <InitialUnknown valueReference="64"/>
    <InitialUnknown valueReference="65"/>
    <InitialUnknown valueReference="66"/>
    <InitialUnknown valueReference="67"/>
  </ModelStructure>
</fmiModelDescription>
