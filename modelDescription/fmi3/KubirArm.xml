<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="KubirArm" instantiationToken="{1a5c89f3-c3a1-4890-44a0-afaa8ffad6d0}" description="One KUBIR-2 arm (seed 001): position servos through ball-screw slider-cranks, load torque, servo error, gripper deflection, shoulder reaction. INTERIM dynamics until src/arm lands." author="biped-cosim developers" version="0.1.0" generationTool="biped-cosim 0.1.0" variableNamingConvention="structured">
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
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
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
    <Float64 name="servo.kp[1]" valueReference="1" description="Position gain of the servo of joint 1" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" min="0" start="45"/>
    <Float64 name="servo.kp[2]" valueReference="2" description="Position gain of the servo of joint 2" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" min="0" start="360"/>
    <Float64 name="servo.kp[3]" valueReference="3" description="Position gain of the servo of joint 3" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" min="0" start="108"/>
    <Float64 name="servo.kp[4]" valueReference="4" description="Position gain of the servo of joint 4" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" min="0" start="18"/>
    <Float64 name="servo.kp[5]" valueReference="5" description="Position gain of the servo of joint 5" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" min="0" start="4.5"/>
    <Float64 name="servo.kd[1]" valueReference="6" description="Rate gain of the servo of joint 1" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" start="2.1"/>
    <Float64 name="servo.kd[2]" valueReference="7" description="Rate gain of the servo of joint 2" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" start="16.8"/>
    <Float64 name="servo.kd[3]" valueReference="8" description="Rate gain of the servo of joint 3" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" start="5.04"/>
    <Float64 name="servo.kd[4]" valueReference="9" description="Rate gain of the servo of joint 4" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" start="0.84"/>
    <Float64 name="servo.kd[5]" valueReference="10" description="Rate gain of the servo of joint 5" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" start="0.21"/>
    <Float64 name="q0[1]" valueReference="11" description="Initial angle of joint 1 (DH θ of seed 001 Table 3.1)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    <Float64 name="q0[2]" valueReference="12" description="Initial angle of joint 2 (DH θ of seed 001 Table 3.1)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    <Float64 name="q0[3]" valueReference="13" description="Initial angle of joint 3 (DH θ of seed 001 Table 3.1)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    <Float64 name="q0[4]" valueReference="14" description="Initial angle of joint 4 (DH θ of seed 001 Table 3.1)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    <Float64 name="q0[5]" valueReference="15" description="Initial angle of joint 5 (DH θ of seed 001 Table 3.1)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    <Int32 name="encoder.ppr" valueReference="16" description="Encoder resolution, pulses per motor revolution (not given by seed 001: chosen)" causality="parameter" variability="fixed" initial="exact" min="1" start="2000"/>
    <Float64 name="q_set[1]" valueReference="17" description="Set-point of joint 1" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="q_set[2]" valueReference="18" description="Set-point of joint 2" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="q_set[3]" valueReference="19" description="Set-point of joint 3" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="q_set[4]" valueReference="20" description="Set-point of joint 4" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="q_set[5]" valueReference="21" description="Set-point of joint 5" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="base.acc.x" valueReference="22" description="Linear acceleration of the shoulder (arm base), x in the arm base frame (from BipedGait)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="base.acc.y" valueReference="23" description="Linear acceleration of the shoulder (arm base), y in the arm base frame (from BipedGait)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="base.acc.z" valueReference="24" description="Linear acceleration of the shoulder (arm base), z in the arm base frame (from BipedGait)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="base.omega.x" valueReference="25" description="Angular velocity of the arm base, x in the arm base frame (from BipedGait; unused by the interim dynamics)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="base.omega.y" valueReference="26" description="Angular velocity of the arm base, y in the arm base frame (from BipedGait; unused by the interim dynamics)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="base.omega.z" valueReference="27" description="Angular velocity of the arm base, z in the arm base frame (from BipedGait; unused by the interim dynamics)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="base.alpha.x" valueReference="28" description="Angular acceleration of the arm base, x in the arm base frame (from BipedGait; unused by the interim dynamics)" causality="input" variability="continuous" unit="rad/s2" displayUnit="deg/s2" start="0"/>
    <Float64 name="base.alpha.y" valueReference="29" description="Angular acceleration of the arm base, y in the arm base frame (from BipedGait; unused by the interim dynamics)" causality="input" variability="continuous" unit="rad/s2" displayUnit="deg/s2" start="0"/>
    <Float64 name="base.alpha.z" valueReference="30" description="Angular acceleration of the arm base, z in the arm base frame (from BipedGait; unused by the interim dynamics)" causality="input" variability="continuous" unit="rad/s2" displayUnit="deg/s2" start="0"/>
    <Float64 name="payload.mass" valueReference="31" description="Payload mass held at the gripper centre" causality="input" variability="continuous" unit="kg" min="0" max="50" start="0"/>
    <Float64 name="q[1]" valueReference="32" description="Angle of joint 1" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="q[2]" valueReference="33" description="Angle of joint 2" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="q[3]" valueReference="34" description="Angle of joint 3" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="q[4]" valueReference="35" description="Angle of joint 4" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="q[5]" valueReference="36" description="Angle of joint 5" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="qd[1]" valueReference="37" description="Rate of joint 1" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="qd[2]" valueReference="38" description="Rate of joint 2" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="qd[3]" valueReference="39" description="Rate of joint 3" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="qd[4]" valueReference="40" description="Rate of joint 4" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="qd[5]" valueReference="41" description="Rate of joint 5" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="ballscrew.shoulder.stroke" valueReference="42" description="Ball-screw stroke of the shoulder slider-crank (from q = 0)" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="ballscrew.elbow.stroke" valueReference="43" description="Ball-screw stroke of the elbow slider-crank (from q = 0)" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="ballscrew.wrist.stroke" valueReference="44" description="Ball-screw stroke of the wrist slider-crank (from q = 0)" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="ballscrew.shoulder.force" valueReference="45" description="Axial force of the shoulder ball screw" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="ballscrew.elbow.force" valueReference="46" description="Axial force of the elbow ball screw" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="ballscrew.wrist.force" valueReference="47" description="Axial force of the wrist ball screw" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="ballscrew.shoulder.motor_torque" valueReference="48" description="Motor torque driving the shoulder ball screw (seed 001 ch. 4)" causality="output" variability="continuous" initial="calculated" unit="N.m" displayUnit="N.mm"/>
    <Float64 name="ballscrew.elbow.motor_torque" valueReference="49" description="Motor torque driving the elbow ball screw (seed 001 ch. 4)" causality="output" variability="continuous" initial="calculated" unit="N.m" displayUnit="N.mm"/>
    <Float64 name="ballscrew.wrist.motor_torque" valueReference="50" description="Motor torque driving the wrist ball screw (seed 001 ch. 4)" causality="output" variability="continuous" initial="calculated" unit="N.m" displayUnit="N.mm"/>
    <Float64 name="ballscrew.shoulder.torque_ratio" valueReference="51" description="Motor torque of the shoulder joint over its rated continuous torque (Table 4.1)" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="ballscrew.elbow.torque_ratio" valueReference="52" description="Motor torque of the elbow joint over its rated continuous torque (Table 4.1)" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="ballscrew.wrist.torque_ratio" valueReference="53" description="Motor torque of the wrist joint over its rated continuous torque (Table 4.1)" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="servo_error[1]" valueReference="54" description="Servo error of joint 1 in encoder pulses (set-point minus angle)" causality="output" variability="continuous" initial="calculated" unit="pulse"/>
    <Float64 name="servo_error[2]" valueReference="55" description="Servo error of joint 2 in encoder pulses (set-point minus angle)" causality="output" variability="continuous" initial="calculated" unit="pulse"/>
    <Float64 name="servo_error[3]" valueReference="56" description="Servo error of joint 3 in encoder pulses (set-point minus angle)" causality="output" variability="continuous" initial="calculated" unit="pulse"/>
    <Float64 name="servo_error[4]" valueReference="57" description="Servo error of joint 4 in encoder pulses (set-point minus angle)" causality="output" variability="continuous" initial="calculated" unit="pulse"/>
    <Float64 name="servo_error[5]" valueReference="58" description="Servo error of joint 5 in encoder pulses (set-point minus angle)" causality="output" variability="continuous" initial="calculated" unit="pulse"/>
    <Float64 name="gripper.rigid.x" valueReference="59" description="Gripper centre of the rigid arm, x in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="gripper.rigid.y" valueReference="60" description="Gripper centre of the rigid arm, y in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="gripper.rigid.z" valueReference="61" description="Gripper centre of the rigid arm, z in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="gripper.deflection.x" valueReference="62" description="Structural deflection of the gripper centre, x in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="gripper.deflection.y" valueReference="63" description="Structural deflection of the gripper centre, y in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="gripper.deflection.z" valueReference="64" description="Structural deflection of the gripper centre, z in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="gripper.total.x" valueReference="65" description="Gripper centre with structural deflection, x in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="gripper.total.y" valueReference="66" description="Gripper centre with structural deflection, y in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="gripper.total.z" valueReference="67" description="Gripper centre with structural deflection, z in the arm base frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="shoulder.force.x" valueReference="68" description="Force the arm exerts on the trunk at the shoulder, x in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="shoulder.force.y" valueReference="69" description="Force the arm exerts on the trunk at the shoulder, y in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="shoulder.force.z" valueReference="70" description="Force the arm exerts on the trunk at the shoulder, z in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="shoulder.moment.x" valueReference="71" description="Moment the arm exerts on the trunk about the shoulder, x in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="shoulder.moment.y" valueReference="72" description="Moment the arm exerts on the trunk about the shoulder, y in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="shoulder.moment.z" valueReference="73" description="Moment the arm exerts on the trunk about the shoulder, z in the arm base frame (for BipedGait)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="32" dependencies="" dependenciesKind=""/>
    <Output valueReference="33" dependencies="" dependenciesKind=""/>
    <Output valueReference="34" dependencies="" dependenciesKind=""/>
    <Output valueReference="35" dependencies="" dependenciesKind=""/>
    <Output valueReference="36" dependencies="" dependenciesKind=""/>
    <Output valueReference="37" dependencies="" dependenciesKind=""/>
    <Output valueReference="38" dependencies="" dependenciesKind=""/>
    <Output valueReference="39" dependencies="" dependenciesKind=""/>
    <Output valueReference="40" dependencies="" dependenciesKind=""/>
    <Output valueReference="41" dependencies="" dependenciesKind=""/>
    <Output valueReference="42" dependencies="" dependenciesKind=""/>
    <Output valueReference="43" dependencies="" dependenciesKind=""/>
    <Output valueReference="44" dependencies="" dependenciesKind=""/>
    <Output valueReference="45" dependencies="18" dependenciesKind="dependent"/>
    <Output valueReference="46" dependencies="19" dependenciesKind="dependent"/>
    <Output valueReference="47" dependencies="20" dependenciesKind="dependent"/>
    <Output valueReference="48" dependencies="18" dependenciesKind="dependent"/>
    <Output valueReference="49" dependencies="19" dependenciesKind="dependent"/>
    <Output valueReference="50" dependencies="20" dependenciesKind="dependent"/>
    <Output valueReference="51" dependencies="18" dependenciesKind="dependent"/>
    <Output valueReference="52" dependencies="19" dependenciesKind="dependent"/>
    <Output valueReference="53" dependencies="20" dependenciesKind="dependent"/>
    <Output valueReference="54" dependencies="17" dependenciesKind="dependent"/>
    <Output valueReference="55" dependencies="18" dependenciesKind="dependent"/>
    <Output valueReference="56" dependencies="19" dependenciesKind="dependent"/>
    <Output valueReference="57" dependencies="20" dependenciesKind="dependent"/>
    <Output valueReference="58" dependencies="21" dependenciesKind="dependent"/>
    <Output valueReference="59" dependencies="" dependenciesKind=""/>
    <Output valueReference="60" dependencies="" dependenciesKind=""/>
    <Output valueReference="61" dependencies="" dependenciesKind=""/>
    <Output valueReference="62" dependencies="22 23 24 31" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="63" dependencies="22 23 24 31" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="64" dependencies="22 23 24 31" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="65" dependencies="22 23 24 31" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="66" dependencies="22 23 24 31" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="67" dependencies="22 23 24 31" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="68" dependencies="22 23 24 31" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="69" dependencies="22 23 24 31" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="70" dependencies="22 23 24 31" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="71" dependencies="22 23 24 31" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="72" dependencies="22 23 24 31" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="73" dependencies="22 23 24 31" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
    <InitialUnknown valueReference="34"/>
    <InitialUnknown valueReference="35"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="37"/>
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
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
    <InitialUnknown valueReference="68"/>
    <InitialUnknown valueReference="69"/>
    <InitialUnknown valueReference="70"/>
    <InitialUnknown valueReference="71"/>
    <InitialUnknown valueReference="72"/>
    <InitialUnknown valueReference="73"/>
  </ModelStructure>
</fmiModelDescription>
