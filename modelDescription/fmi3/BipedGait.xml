<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BipedGait" instantiationToken="{eb789357-c0fd-ebd3-a1cd-57c5e6b6167f}" description="Biped gait of C.-B. Kim and W.-T. Kim, &quot;A study on the motion trajectory planning and dynamic simulation of biped walking robot&quot;, Inha University, from the ten walking parameters of its Table 1: trunk motion that keeps the ZMP on plan (eq. 3.5), leg and trunk joint motion and torques (eqs. 4.3-4.4) under the arms' shoulder wrenches, actual ZMP and margin, ground reactions, shoulder motion for the arms." author="biped-cosim contributors" version="0.1.0" copyright="Copyright (c) 2026 biped-cosim contributors" license="MIT OR Apache-2.0" generationTool="biped-cosim 0.1.0" generationDateAndTime="2026-12-21T00:00:00Z" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="BipedGait" canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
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
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="1">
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
  <DefaultExperiment startTime="0" stopTime="3.4" tolerance="0.000001" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="S_x" valueReference="1" description="Step length (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.4"/>
    <Float64 name="S_theta" valueReference="2" description="Walking rotation angle per two-step cycle (turning; not on a slope) (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0"/>
    <Float64 name="H_a" valueReference="3" description="Hip lag displacement (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="0"/>
    <Float64 name="H_b" valueReference="4" description="Hip lateral displacement at mid-step (positive: toward the supporting foot, Table 1) (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="-0.03"/>
    <Float64 name="H_theta" valueReference="5" description="Hip rotation angle (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-0.5" max="0.5" start="0"/>
    <Float64 name="H_h" valueReference="6" description="Hip (trunk base TB) height (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.001" max="5" start="1"/>
    <Float64 name="alpha_d" valueReference="7" description="Departure angle of the foot (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1.2" max="1.2" start="0.34907"/>
    <Float64 name="alpha_p" valueReference="8" description="Contact angle of the foot (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1.2" max="1.2" start="-0.17453"/>
    <Float64 name="g_theta" valueReference="9" description="Slope angle of the ground (walked uphill) (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-0.6" max="0.6" start="0"/>
    <Float64 name="S_h" valueReference="10" description="Maximum height of the swinging foot (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" max="1" start="0.05"/>
    <Float64 name="T_d" valueReference="11" description="Duration of the depart phase (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.001" max="100" start="0.2"/>
    <Float64 name="T_s" valueReference="12" description="Duration of the swing phase (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.001" max="100" start="0.2"/>
    <Float64 name="T_p" valueReference="13" description="Duration of the place phase (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.001" max="100" start="0.2"/>
    <Int32 name="n_steps" valueReference="14" description="Number of steps of a walk from standing to standing, left support first (ignored when continuous)" causality="parameter" variability="fixed" initial="exact" min="1" max="2000" start="4"/>
    <Boolean name="continuous" valueReference="15" description="Walk continuously (the periodic two-step cycle of (3.6), repeated) instead of n_steps steps" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="T_stand" valueReference="16" description="Standing time before and after a walk of n_steps steps (ignored when continuous)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.001" max="100" start="0.5"/>
    <Float64 name="payload_expected" valueReference="17" description="Expected mass carried at the shoulders (half on each), which the trunk motion is planned to balance; the actual load comes from the wrench inputs" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0" max="100" start="0"/>
    <Float64 name="payload_offset.x" valueReference="18" description="Centre of the expected mass of each side relative to its shoulder, x in the shoulder frame (mirrored in y for the right side); e.g. the centre of mass of arm and payload in the working pose" causality="parameter" variability="fixed" initial="exact" unit="m" min="-5" max="5" start="0"/>
    <Float64 name="payload_offset.y" valueReference="19" description="Centre of the expected mass of each side relative to its shoulder, y in the shoulder frame (mirrored in y for the right side); e.g. the centre of mass of arm and payload in the working pose" causality="parameter" variability="fixed" initial="exact" unit="m" min="-5" max="5" start="0"/>
    <Float64 name="payload_offset.z" valueReference="20" description="Centre of the expected mass of each side relative to its shoulder, z in the shoulder frame (mirrored in y for the right side); e.g. the centre of mass of arm and payload in the working pose" causality="parameter" variability="fixed" initial="exact" unit="m" min="-5" max="5" start="0"/>
    <Float64 name="payload_inertia.xx" valueReference="21" description="Inertia tensor of each side's expected load about its centre (payload_offset), component xx in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="-100" max="100" start="0"/>
    <Float64 name="payload_inertia.yy" valueReference="22" description="Inertia tensor of each side's expected load about its centre (payload_offset), component yy in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="-100" max="100" start="0"/>
    <Float64 name="payload_inertia.zz" valueReference="23" description="Inertia tensor of each side's expected load about its centre (payload_offset), component zz in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="-100" max="100" start="0"/>
    <Float64 name="payload_inertia.xy" valueReference="24" description="Inertia tensor of each side's expected load about its centre (payload_offset), component xy in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="-100" max="100" start="0"/>
    <Float64 name="payload_inertia.xz" valueReference="25" description="Inertia tensor of each side's expected load about its centre (payload_offset), component xz in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="-100" max="100" start="0"/>
    <Float64 name="payload_inertia.yz" valueReference="26" description="Inertia tensor of each side's expected load about its centre (payload_offset), component yz in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="-100" max="100" start="0"/>
    <Float64 name="friction_coefficient" valueReference="27" description="Coulomb friction coefficient of sole and ground, against which every foot load is judged (contact_L/R outputs, contact_feasible, logStatusWarning); rubber on a dry floor is 0.6-0.8" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.001" max="10" start="0.6"/>
    <Float64 name="wrench_L.force.x" valueReference="28" description="Force the left arm exerts on the trunk at its shoulder, x in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="wrench_L.force.y" valueReference="29" description="Force the left arm exerts on the trunk at its shoulder, y in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="wrench_L.force.z" valueReference="30" description="Force the left arm exerts on the trunk at its shoulder, z in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="wrench_L.moment.x" valueReference="31" description="Moment the left arm exerts on the trunk at its shoulder (about the shoulder point), x in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="wrench_L.moment.y" valueReference="32" description="Moment the left arm exerts on the trunk at its shoulder (about the shoulder point), y in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="wrench_L.moment.z" valueReference="33" description="Moment the left arm exerts on the trunk at its shoulder (about the shoulder point), z in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="wrench_R.force.x" valueReference="34" description="Force the right arm exerts on the trunk at its shoulder, x in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="wrench_R.force.y" valueReference="35" description="Force the right arm exerts on the trunk at its shoulder, y in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="wrench_R.force.z" valueReference="36" description="Force the right arm exerts on the trunk at its shoulder, z in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="wrench_R.moment.x" valueReference="37" description="Moment the right arm exerts on the trunk at its shoulder (about the shoulder point), x in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="wrench_R.moment.y" valueReference="38" description="Moment the right arm exerts on the trunk at its shoulder (about the shoulder point), y in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="wrench_R.moment.z" valueReference="39" description="Moment the right arm exerts on the trunk at its shoulder (about the shoulder point), z in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="q" valueReference="40" description="Joint angles L1..L6, R1..R6, T1, T2 (DH numbering of Kim &amp; Kim, Table 2); no declared range: neither the paper nor data/biped.toml gives joint ranges (the trunk plan is refused beyond |T1|, |T2| = 1.2 rad on its 1 ms grid)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg">
      <Dimension start="14"/>
    </Float64>
    <Float64 name="qd" valueReference="54" description="Joint rates L1..L6, R1..R6, T1, T2" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s">
      <Dimension start="14"/>
    </Float64>
    <Float64 name="tau" valueReference="68" description="Joint torques L1..L6, R1..R6, T1, T2 (eqs. 4.3-4.4; on link i from link i-1 about its axis); no declared range: data/biped.toml gives no actuator ratings" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="14"/>
    </Float64>
    <Float64 name="zmp.planned.x" valueReference="82" description="Planned ZMP, x in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="zmp.planned.y" valueReference="83" description="Planned ZMP, y in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="zmp.actual.x" valueReference="84" description="Actual ZMP with the shoulder wrenches, x in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="zmp.actual.y" valueReference="85" description="Actual ZMP with the shoulder wrenches, y in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="zmp.margin" valueReference="86" description="ZMP stability margin: signed distance of the actual ZMP to the support polygon edge (&gt; 0 inside)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Int32 name="support_phase" valueReference="87" description="Supporting foot: 1 left, 2 right, 0 both (standing)" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="step_phase" valueReference="88" description="Phase of the swinging foot: 1 depart, 2 swing, 3 place, 0 standing" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="foot_L.x" valueReference="89" description="Pose of the left foot base frame: x in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="foot_L.y" valueReference="90" description="Pose of the left foot base frame: y in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="foot_L.z" valueReference="91" description="Pose of the left foot base frame: z in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="foot_L.yaw" valueReference="92" description="Pose of the left foot base frame: yaw in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="foot_L.pitch" valueReference="93" description="Pose of the left foot base frame: pitch in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="foot_R.x" valueReference="94" description="Pose of the right foot base frame: x in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="foot_R.y" valueReference="95" description="Pose of the right foot base frame: y in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="foot_R.z" valueReference="96" description="Pose of the right foot base frame: z in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="foot_R.yaw" valueReference="97" description="Pose of the right foot base frame: yaw in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="foot_R.pitch" valueReference="98" description="Pose of the right foot base frame: pitch in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="hip.x" valueReference="99" description="Pose of the trunk base frame TB (hip): x in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="hip.y" valueReference="100" description="Pose of the trunk base frame TB (hip): y in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="hip.z" valueReference="101" description="Pose of the trunk base frame TB (hip): z in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="hip.yaw" valueReference="102" description="Pose of the trunk base frame TB (hip): yaw in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="grf_L.x" valueReference="103" description="Ground reaction on the left foot, x in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="grf_L.y" valueReference="104" description="Ground reaction on the left foot, y in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="grf_L.z" valueReference="105" description="Ground reaction on the left foot, z in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="grf_R.x" valueReference="106" description="Ground reaction on the right foot, x in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="grf_R.y" valueReference="107" description="Ground reaction on the right foot, y in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="grf_R.z" valueReference="108" description="Ground reaction on the right foot, z in the inertial frame" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="contact_L.normal_force" valueReference="109" description="Normal force (along the ground normal; &gt; 0 when the ground pushes) of the left foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="contact_L.friction_needed" valueReference="110" description="Friction coefficient the load needs, |f_t| / f_n of the left foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="contact_L.cop.x" valueReference="111" description="Centre of pressure, x in the inertial frame, of the left foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="contact_L.cop.y" valueReference="112" description="Centre of pressure, y in the inertial frame, of the left foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="contact_L.cop_margin" valueReference="113" description="Signed distance of the centre of pressure inside the contact area (&gt; 0 inside; at best 0 on a toe or heel line) of the left foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="contact_R.normal_force" valueReference="114" description="Normal force (along the ground normal; &gt; 0 when the ground pushes) of the right foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="contact_R.friction_needed" valueReference="115" description="Friction coefficient the load needs, |f_t| / f_n of the right foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="contact_R.cop.x" valueReference="116" description="Centre of pressure, x in the inertial frame, of the right foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="contact_R.cop.y" valueReference="117" description="Centre of pressure, y in the inertial frame, of the right foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="contact_R.cop_margin" valueReference="118" description="Signed distance of the centre of pressure inside the contact area (&gt; 0 inside; at best 0 on a toe or heel line) of the right foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Boolean name="contact_feasible" valueReference="119" description="The ground can produce both foot loads at this instant: total and each loaded foot's normal force &gt; 0, friction needed &lt;= friction_coefficient, each centre of pressure inside its foot's contact area (whole sole, or toe/heel line while the foot rotates). The first instant of a run where it is false is logged (logStatusWarning)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="shoulder_L.acc.x" valueReference="120" description="Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|), of the left shoulder, x in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="shoulder_L.acc.y" valueReference="121" description="Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|), of the left shoulder, y in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="shoulder_L.acc.z" valueReference="122" description="Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|), of the left shoulder, z in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="shoulder_L.omega.x" valueReference="123" description="Angular velocity of the left shoulder, x in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="shoulder_L.omega.y" valueReference="124" description="Angular velocity of the left shoulder, y in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="shoulder_L.omega.z" valueReference="125" description="Angular velocity of the left shoulder, z in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="shoulder_L.alpha.x" valueReference="126" description="Angular acceleration of the left shoulder, x in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="shoulder_L.alpha.y" valueReference="127" description="Angular acceleration of the left shoulder, y in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="shoulder_L.alpha.z" valueReference="128" description="Angular acceleration of the left shoulder, z in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="shoulder_R.acc.x" valueReference="129" description="Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|), of the right shoulder, x in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="shoulder_R.acc.y" valueReference="130" description="Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|), of the right shoulder, y in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="shoulder_R.acc.z" valueReference="131" description="Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|), of the right shoulder, z in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="shoulder_R.omega.x" valueReference="132" description="Angular velocity of the right shoulder, x in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="shoulder_R.omega.y" valueReference="133" description="Angular velocity of the right shoulder, y in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="shoulder_R.omega.z" valueReference="134" description="Angular velocity of the right shoulder, z in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="shoulder_R.alpha.x" valueReference="135" description="Angular acceleration of the right shoulder, x in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="shoulder_R.alpha.y" valueReference="136" description="Angular acceleration of the right shoulder, y in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64 name="shoulder_R.alpha.z" valueReference="137" description="Angular acceleration of the right shoulder, z in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated" unit="rad/s2" displayUnit="deg/s2"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="40" dependencies="" dependenciesKind=""/>
    <Output valueReference="54" dependencies="" dependenciesKind=""/>
    <Output valueReference="68" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="82" dependencies="" dependenciesKind=""/>
    <Output valueReference="83" dependencies="" dependenciesKind=""/>
    <Output valueReference="84" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="85" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="86" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="87" dependencies="" dependenciesKind=""/>
    <Output valueReference="88" dependencies="" dependenciesKind=""/>
    <Output valueReference="89" dependencies="" dependenciesKind=""/>
    <Output valueReference="90" dependencies="" dependenciesKind=""/>
    <Output valueReference="91" dependencies="" dependenciesKind=""/>
    <Output valueReference="92" dependencies="" dependenciesKind=""/>
    <Output valueReference="93" dependencies="" dependenciesKind=""/>
    <Output valueReference="94" dependencies="" dependenciesKind=""/>
    <Output valueReference="95" dependencies="" dependenciesKind=""/>
    <Output valueReference="96" dependencies="" dependenciesKind=""/>
    <Output valueReference="97" dependencies="" dependenciesKind=""/>
    <Output valueReference="98" dependencies="" dependenciesKind=""/>
    <Output valueReference="99" dependencies="" dependenciesKind=""/>
    <Output valueReference="100" dependencies="" dependenciesKind=""/>
    <Output valueReference="101" dependencies="" dependenciesKind=""/>
    <Output valueReference="102" dependencies="" dependenciesKind=""/>
    <Output valueReference="103" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="104" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="105" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="106" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="107" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="108" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="109" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="110" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="111" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="112" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="113" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="114" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="115" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="116" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="117" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="118" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="119" dependencies="28 29 30 31 32 33 34 35 36 37 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="120" dependencies="" dependenciesKind=""/>
    <Output valueReference="121" dependencies="" dependenciesKind=""/>
    <Output valueReference="122" dependencies="" dependenciesKind=""/>
    <Output valueReference="123" dependencies="" dependenciesKind=""/>
    <Output valueReference="124" dependencies="" dependenciesKind=""/>
    <Output valueReference="125" dependencies="" dependenciesKind=""/>
    <Output valueReference="126" dependencies="" dependenciesKind=""/>
    <Output valueReference="127" dependencies="" dependenciesKind=""/>
    <Output valueReference="128" dependencies="" dependenciesKind=""/>
    <Output valueReference="129" dependencies="" dependenciesKind=""/>
    <Output valueReference="130" dependencies="" dependenciesKind=""/>
    <Output valueReference="131" dependencies="" dependenciesKind=""/>
    <Output valueReference="132" dependencies="" dependenciesKind=""/>
    <Output valueReference="133" dependencies="" dependenciesKind=""/>
    <Output valueReference="134" dependencies="" dependenciesKind=""/>
    <Output valueReference="135" dependencies="" dependenciesKind=""/>
    <Output valueReference="136" dependencies="" dependenciesKind=""/>
    <Output valueReference="137" dependencies="" dependenciesKind=""/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="54"/>
    <InitialUnknown valueReference="68"/>
    <InitialUnknown valueReference="82"/>
    <InitialUnknown valueReference="83"/>
    <InitialUnknown valueReference="84"/>
    <InitialUnknown valueReference="85"/>
    <InitialUnknown valueReference="86"/>
    <InitialUnknown valueReference="87"/>
    <InitialUnknown valueReference="88"/>
    <InitialUnknown valueReference="89"/>
    <InitialUnknown valueReference="90"/>
    <InitialUnknown valueReference="91"/>
    <InitialUnknown valueReference="92"/>
    <InitialUnknown valueReference="93"/>
    <InitialUnknown valueReference="94"/>
    <InitialUnknown valueReference="95"/>
    <InitialUnknown valueReference="96"/>
    <InitialUnknown valueReference="97"/>
    <InitialUnknown valueReference="98"/>
    <InitialUnknown valueReference="99"/>
    <InitialUnknown valueReference="100"/>
    <InitialUnknown valueReference="101"/>
    <InitialUnknown valueReference="102"/>
    <InitialUnknown valueReference="103"/>
    <InitialUnknown valueReference="104"/>
    <InitialUnknown valueReference="105"/>
    <InitialUnknown valueReference="106"/>
    <InitialUnknown valueReference="107"/>
    <InitialUnknown valueReference="108"/>
    <InitialUnknown valueReference="109"/>
    <InitialUnknown valueReference="110"/>
    <InitialUnknown valueReference="111"/>
    <InitialUnknown valueReference="112"/>
    <InitialUnknown valueReference="113"/>
    <InitialUnknown valueReference="114"/>
    <InitialUnknown valueReference="115"/>
    <InitialUnknown valueReference="116"/>
    <InitialUnknown valueReference="117"/>
    <InitialUnknown valueReference="118"/>
    <InitialUnknown valueReference="119"/>
    <InitialUnknown valueReference="120"/>
    <InitialUnknown valueReference="121"/>
    <InitialUnknown valueReference="122"/>
    <InitialUnknown valueReference="123"/>
    <InitialUnknown valueReference="124"/>
    <InitialUnknown valueReference="125"/>
    <InitialUnknown valueReference="126"/>
    <InitialUnknown valueReference="127"/>
    <InitialUnknown valueReference="128"/>
    <InitialUnknown valueReference="129"/>
    <InitialUnknown valueReference="130"/>
    <InitialUnknown valueReference="131"/>
    <InitialUnknown valueReference="132"/>
    <InitialUnknown valueReference="133"/>
    <InitialUnknown valueReference="134"/>
    <InitialUnknown valueReference="135"/>
    <InitialUnknown valueReference="136"/>
    <InitialUnknown valueReference="137"/>
  </ModelStructure>
</fmiModelDescription>
