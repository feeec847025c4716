<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="KubirArm" guid="{662ad1b7-3450-ed0a-55fb-b6ac0d83b553}" description="One KUBIR-2 arm of G.-W. Lim, &quot;Two Arms Design and Dynamic Analysis of Biped Walking Robot&quot;, M.S. thesis, Korea Maritime University, 2007: position servos through motor, reduction, ball screw and slider-crank (eq. 3.8), rigid-body dynamics on the moving shoulder, load torque (eq. 4.5), servo error (Table 5.5), gripper deflection (Table 5.3), shoulder reaction wrench." author="biped-cosim contributors" version="0.1.0" copyright="Copyright (c) 2026 biped-cosim contributors" license="MIT OR Apache-2.0" generationTool="biped-cosim 0.1.0" generationDateAndTime="2026-12-21T00:00:00Z" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="KubirArm" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="q0[1]" valueReference="1" description="Initial angle of joint 1 (DH θ of Lim (2007), Table 3.1; default: the load-test posture of its ch. 5); range -90 .. 90 deg (data/kubir2.toml link[1].q_range_deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q0[2]" valueReference="2" description="Initial angle of joint 2 (DH θ of Lim (2007), Table 3.1; default: the load-test posture of its ch. 5); range -60 .. 60 deg (data/kubir2.toml link[2].q_range_deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.0471975511965976" max="1.0471975511965976" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q0[3]" valueReference="3" description="Initial angle of joint 3 (DH θ of Lim (2007), Table 3.1; default: the load-test posture of its ch. 5); range -15 .. 90 deg (data/kubir2.toml link[3].q_range_deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-0.2617993877991494" max="1.5707963267948966" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q0[4]" valueReference="4" description="Initial angle of joint 4 (DH θ of Lim (2007), Table 3.1; default: the load-test posture of its ch. 5); range 40 .. 140 deg (data/kubir2.toml link[4].q_range_deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.6981317007977318" max="2.443460952792061" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="q0[5]" valueReference="5" description="Initial angle of joint 5 (DH θ of Lim (2007), Table 3.1; default: the load-test posture of its ch. 5); range -180 .. 180 deg (data/kubir2.toml link[5].q_range_deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_set[1]" valueReference="6" description="Set-point of joint 1; range -90 .. 90 deg (data/kubir2.toml link[1].q_range_deg) (a doStep with a set-point beyond it is discarded)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_set[2]" valueReference="7" description="Set-point of joint 2; range -60 .. 60 deg (data/kubir2.toml link[2].q_range_deg) (a doStep with a set-point beyond it is discarded)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1.0471975511965976" max="1.0471975511965976" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_set[3]" valueReference="8" description="Set-point of joint 3; range -15 .. 90 deg (data/kubir2.toml link[3].q_range_deg) (a doStep with a set-point beyond it is discarded)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-0.2617993877991494" max="1.5707963267948966" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_set[4]" valueReference="9" description="Set-point of joint 4; range 40 .. 140 deg (data/kubir2.toml link[4].q_range_deg) (a doStep with a set-point beyond it is discarded)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="0.6981317007977318" max="2.443460952792061" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="q_set[5]" valueReference="10" description="Set-point of joint 5; range -180 .. 180 deg (data/kubir2.toml link[5].q_range_deg) (a doStep with a set-point beyond it is discarded)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="base.acc.x" valueReference="11" description="Linear acceleration of the shoulder (arm base, without gravity), x in the arm base frame (from BipedGait)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="base.acc.y" valueReference="12" description="Linear acceleration of the shoulder (arm base, without gravity), y in the arm base frame (from BipedGait)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="base.acc.z" valueReference="13" description="Linear acceleration of the shoulder (arm base, without gravity), z in the arm base frame (from BipedGait)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="base.omega.x" valueReference="14" description="Angular velocity of the arm base, x in the arm base frame (from BipedGait)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="base.omega.y" valueReference="15" description="Angular velocity of the arm base, y in the arm base frame (from BipedGait)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="base.omega.z" valueReference="16" description="Angular velocity of the arm base, z in the arm base frame (from BipedGait)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="base.alpha.x" valueReference="17" description="Angular acceleration of the arm base, x in the arm base frame (from BipedGait)" causality="input" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="base.alpha.y" valueReference="18" description="Angular acceleration of the arm base, y in the arm base frame (from BipedGait)" causality="input" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="base.alpha.z" valueReference="19" description="Angular acceleration of the arm base, z in the arm base frame (from BipedGait)" causality="input" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="payload.mass" valueReference="20" description="Payload mass held at the gripper centre" causality="input" variability="continuous">
      <Real unit="kg" min="0" max="50" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="21" description="Angle of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="22" description="Angle of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="23" description="Angle of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q[4]" valueReference="24" description="Angle of joint 4" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q[5]" valueReference="25" description="Angle of joint 5" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="qd[1]" valueReference="26" description="Rate of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[2]" valueReference="27" description="Rate of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[3]" valueReference="28" description="Rate of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[4]" valueReference="29" description="Rate of joint 4" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[5]" valueReference="30" description="Rate of joint 5" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="joint_torque[1]" valueReference="31" description="Torque the drive applies at joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="joint_torque[2]" valueReference="32" description="Torque the drive applies at joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="joint_torque[3]" valueReference="33" description="Torque the drive applies at joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="joint_torque[4]" valueReference="34" description="Torque the drive applies at joint 4" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="joint_torque[5]" valueReference="35" description="Torque the drive applies at joint 5" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="torque_ratio[1]" valueReference="36" description="Motor torque of joint 1 over its rated continuous torque (screw joints: Table 4.1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="torque_ratio[2]" valueReference="37" description="Motor torque of joint 2 over its rated continuous torque (screw joints: Table 4.1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="torque_ratio[3]" valueReference="38" description="Motor torque of joint 3 over its rated continuous torque (screw joints: Table 4.1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="torque_ratio[4]" valueReference="39" description="Motor torque of joint 4 over its rated continuous torque (screw joints: Table 4.1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="torque_ratio[5]" valueReference="40" description="Motor torque of joint 5 over its rated continuous torque (screw joints: Table 4.1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="ballscrew.shoulder.stroke" valueReference="41" description="Ball-screw stroke of the shoulder slider-crank (eq. 3.8); range: the screw travel 0.14 .. 0.26 m of data/kubir2.toml (chosen; a step that would leave it is discarded)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm" min="0.14" max="0.26"/>
    </ScalarVariable>
    <ScalarVariable name="ballscrew.elbow.stroke" valueReference="42" description="Ball-screw stroke of the elbow slider-crank (eq. 3.8); range: the screw travel 0.095 .. 0.235 m of data/kubir2.toml (chosen; a step that would leave it is discarded)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm" min="0.095" max="0.235"/>
    </ScalarVariable>
    <ScalarVariable name="ballscrew.wrist.stroke" valueReference="43" description="Ball-screw stroke of the wrist slider-crank (eq. 3.8); range: the screw travel 0.07 .. 0.13 m of data/kubir2.toml (chosen; a step that would leave it is discarded)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm" min="0.07" max="0.13"/>
    </ScalarVariable>
    <ScalarVariable name="ballscrew.shoulder.force" valueReference="44" description="Axial force of the shoulder ball screw" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="ballscrew.elbow.force" valueReference="45" description="Axial force of the elbow ball screw" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="ballscrew.wrist.force" valueReference="46" description="Axial force of the wrist ball screw" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="ballscrew.shoulder.motor_torque" valueReference="47" description="Motor torque driving the shoulder ball screw (eq. 4.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" displayUnit="N.mm"/>
    </ScalarVariable>
    <ScalarVariable name="ballscrew.elbow.motor_torque" valueReference="48" description="Motor torque driving the elbow ball screw (eq. 4.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" displayUnit="N.mm"/>
    </ScalarVariable>
    <ScalarVariable name="ballscrew.wrist.motor_torque" valueReference="49" description="Motor torque driving the wrist ball screw (eq. 4.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" displayUnit="N.mm"/>
    </ScalarVariable>
    <ScalarVariable name="ballscrew.shoulder.servo_error" valueReference="50" description="Servo error of the shoulder motor in encoder pulses (set-point minus actual, Table 5.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="pulse"/>
    </ScalarVariable>
    <ScalarVariable name="ballscrew.elbow.servo_error" valueReference="51" description="Servo error of the elbow motor in encoder pulses (set-point minus actual, Table 5.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="pulse"/>
    </ScalarVariable>
    <ScalarVariable name="ballscrew.wrist.servo_error" valueReference="52" description="Servo error of the wrist motor in encoder pulses (set-point minus actual, Table 5.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="pulse"/>
    </ScalarVariable>
    <ScalarVariable name="gripper.rigid.x" valueReference="53" description="Gripper centre of the rigid arm, x in the arm base frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="gripper.rigid.y" valueReference="54" description="Gripper centre of the rigid arm, y in the arm base frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="gripper.rigid.z" valueReference="55" description="Gripper centre of the rigid arm, z in the arm base frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="gripper.deflection.x" valueReference="56" description="Structural deflection of the gripper centre, x in the arm base frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="gripper.deflection.y" valueReference="57" description="Structural deflection of the gripper centre, y in the arm base frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="gripper.deflection.z" valueReference="58" description="Structural deflection of the gripper centre, z in the arm base frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="gripper.total.x" valueReference="59" description="Gripper centre with structural deflection, x in the arm base frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="gripper.total.y" valueReference="60" description="Gripper centre with structural deflection, y in the arm base frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="gripper.total.z" valueReference="61" description="Gripper centre with structural deflection, z in the arm base frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder.force.x" valueReference="62" description="Force the arm exerts on the trunk at the shoulder, x in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder.force.y" valueReference="63" description="Force the arm exerts on the trunk at the shoulder, y in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder.force.z" valueReference="64" description="Force the arm exerts on the trunk at the shoulder, z in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder.moment.x" valueReference="65" description="Moment the arm exerts on the trunk about the shoulder, x in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder.moment.y" valueReference="66" description="Moment the arm exerts on the trunk about the shoulder, y in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder.moment.z" valueReference="67" description="Moment the arm exerts on the trunk about the shoulder, z in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="start_at_rest" valueReference="68" description="Start at rest in static equilibrium: the joint angles at which the servo loops hold the set-points q_set against gravity, the payload and the base acceleration (q0 is Newton's first guess), found when initialisation ends and again at the start of the first doStep with the inputs the master has connected by then, so a system starts without a transient. false: start at q0 with zero servo error (the arm then sags into its load)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="22" dependencies="" dependenciesKind=""/>
      <Unknown index="23" dependencies="" dependenciesKind=""/>
      <Unknown index="24" dependencies="" dependenciesKind=""/>
      <Unknown index="25" dependencies="" dependenciesKind=""/>
      <Unknown index="26" dependencies="" dependenciesKind=""/>
      <Unknown index="27" dependencies="" dependenciesKind=""/>
      <Unknown index="28" dependencies="" dependenciesKind=""/>
      <Unknown index="29" dependencies="" dependenciesKind=""/>
      <Unknown index="30" dependencies="" dependenciesKind=""/>
      <Unknown index="31" dependencies="" dependenciesKind=""/>
      <Unknown index="32" dependencies="7" dependenciesKind="dependent"/>
      <Unknown index="33" dependencies="8 21" dependenciesKind="dependent dependent"/>
      <Unknown index="34" dependencies="9 21" dependenciesKind="dependent dependent"/>
      <Unknown index="35" dependencies="10 21" dependenciesKind="dependent dependent"/>
      <Unknown index="36" dependencies="11" dependenciesKind="dependent"/>
      <Unknown index="37" dependencies="7" dependenciesKind="dependent"/>
      <Unknown index="38" dependencies="8 21" dependenciesKind="dependent dependent"/>
      <Unknown index="39" dependencies="9 21" dependenciesKind="dependent dependent"/>
      <Unknown index="40" dependencies="10 21" dependenciesKind="dependent dependent"/>
      <Unknown index="41" dependencies="11" dependenciesKind="dependent"/>
      <Unknown index="42" dependencies="" dependenciesKind=""/>
      <Unknown index="43" dependencies="" dependenciesKind=""/>
      <Unknown index="44" dependencies="" dependenciesKind=""/>
      <Unknown index="45" dependencies="8 21" dependenciesKind="dependent dependent"/>
      <Unknown index="46" dependencies="9 21" dependenciesKind="dependent dependent"/>
      <Unknown index="47" dependencies="10 21" dependenciesKind="dependent dependent"/>
      <Unknown index="48" dependencies="8 21" dependenciesKind="dependent dependent"/>
      <Unknown index="49" dependencies="9 21" dependenciesKind="dependent dependent"/>
      <Unknown index="50" dependencies="10 21" dependenciesKind="dependent dependent"/>
      <Unknown index="51" dependencies="8" dependenciesKind="dependent"/>
      <Unknown index="52" dependencies="9" dependenciesKind="dependent"/>
      <Unknown index="53" dependencies="10" dependenciesKind="dependent"/>
      <Unknown index="54" dependencies="" dependenciesKind=""/>
      <Unknown index="55" dependencies="" dependenciesKind=""/>
      <Unknown index="56" dependencies="" dependenciesKind=""/>
      <Unknown index="57" dependencies="12 13 14 21" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="58" dependencies="12 13 14 21" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="59" dependencies="12 13 14 21" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="60" dependencies="12 13 14 21" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="61" dependencies="12 13 14 21" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="62" dependencies="12 13 14 21" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="63" dependencies="7 8 9 10 11 12 13 14 15 16 17 18 19 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="64" dependencies="7 8 9 10 11 12 13 14 15 16 17 18 19 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="65" dependencies="7 8 9 10 11 12 13 14 15 16 17 18 19 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="66" dependencies="7 8 9 10 11 12 13 14 15 16 17 18 19 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="67" dependencies="7 8 9 10 11 12 13 14 15 16 17 18 19 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="68" dependencies="7 8 9 10 11 12 13 14 15 16 17 18 19 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
