<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="BipedGait" guid="{bbca7bfb-4de0-c64f-3b13-e472e3b0db51}" description="Biped gait of C.-B. Kim and W.-T. Kim, &quot;A study on the motion trajectory planning and dynamic simulation of biped walking robot&quot;, Inha University, from the ten walking parameters of its Table 1: trunk motion that keeps the ZMP on plan (eq. 3.5), leg and trunk joint motion and torques (eqs. 4.3-4.4) under the arms' shoulder wrenches, actual ZMP and margin, ground reactions, shoulder motion for the arms." author="biped-cosim contributors" version="0.1.0" copyright="Copyright (c) 2026 biped-cosim contributors" license="MIT OR Apache-2.0" generationTool="biped-cosim 0.1.0" generationDateAndTime="2026-12-21T00:00:00Z" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="BipedGait" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="S_x" valueReference="1" description="Step length (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="S_theta" valueReference="2" description="Walking rotation angle per two-step cycle (turning; not on a slope) (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="H_a" valueReference="3" description="Hip lag displacement (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="H_b" valueReference="4" description="Hip lateral displacement at mid-step (positive: toward the supporting foot, Table 1) (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="-0.03"/>
    </ScalarVariable>
    <ScalarVariable name="H_theta" valueReference="5" description="Hip rotation angle (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-0.5" max="0.5" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="H_h" valueReference="6" description="Hip (trunk base TB) height (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="5" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_d" valueReference="7" description="Departure angle of the foot (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.2" max="1.2" start="0.34907"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_p" valueReference="8" description="Contact angle of the foot (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.2" max="1.2" start="-0.17453"/>
    </ScalarVariable>
    <ScalarVariable name="g_theta" valueReference="9" description="Slope angle of the ground (walked uphill) (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-0.6" max="0.6" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="S_h" valueReference="10" description="Maximum height of the swinging foot (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="T_d" valueReference="11" description="Duration of the depart phase (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="T_s" valueReference="12" description="Duration of the swing phase (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="T_p" valueReference="13" description="Duration of the place phase (Kim &amp; Kim, Table 1); default: Table 4, experiment 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="n_steps" valueReference="14" description="Number of steps of a walk from standing to standing, left support first (ignored when continuous)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2000" start="4"/>
    </ScalarVariable>
    <ScalarVariable name="continuous" valueReference="15" description="Walk continuously (the periodic two-step cycle of (3.6), repeated) instead of n_steps steps" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="T_stand" valueReference="16" description="Standing time before and after a walk of n_steps steps (ignored when continuous)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="payload_expected" valueReference="17" description="Expected mass carried at the shoulders (half on each), which the trunk motion is planned to balance; the actual load comes from the wrench inputs" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" max="100" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="payload_offset.x" valueReference="18" description="Centre of the expected mass of each side relative to its shoulder, x in the shoulder frame (mirrored in y for the right side); e.g. the centre of mass of arm and payload in the working pose" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-5" max="5" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="payload_offset.y" valueReference="19" description="Centre of the expected mass of each side relative to its shoulder, y in the shoulder frame (mirrored in y for the right side); e.g. the centre of mass of arm and payload in the working pose" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-5" max="5" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="payload_offset.z" valueReference="20" description="Centre of the expected mass of each side relative to its shoulder, z in the shoulder frame (mirrored in y for the right side); e.g. the centre of mass of arm and payload in the working pose" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-5" max="5" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="payload_inertia.xx" valueReference="21" description="Inertia tensor of each side's expected load about its centre (payload_offset), component xx in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="-100" max="100" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="payload_inertia.yy" valueReference="22" description="Inertia tensor of each side's expected load about its centre (payload_offset), component yy in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="-100" max="100" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="payload_inertia.zz" valueReference="23" description="Inertia tensor of each side's expected load about its centre (payload_offset), component zz in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="-100" max="100" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="payload_inertia.xy" valueReference="24" description="Inertia tensor of each side's expected load about its centre (payload_offset), component xy in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="-100" max="100" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="payload_inertia.xz" valueReference="25" description="Inertia tensor of each side's expected load about its centre (payload_offset), component xz in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="-100" max="100" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="payload_inertia.yz" valueReference="26" description="Inertia tensor of each side's expected load about its centre (payload_offset), component yz in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="-100" max="100" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="friction_coefficient" valueReference="27" description="Coulomb friction coefficient of sole and ground, against which every foot load is judged (contact_L/R outputs, contact_feasible, logStatusWarning); rubber on a dry floor is 0.6-0.8" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.001" max="10" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_L.force.x" valueReference="28" description="Force the left arm exerts on the trunk at its shoulder, x in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_L.force.y" valueReference="29" description="Force the left arm exerts on the trunk at its shoulder, y in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_L.force.z" valueReference="30" description="Force the left arm exerts on the trunk at its shoulder, z in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_L.moment.x" valueReference="31" description="Moment the left arm exerts on the trunk at its shoulder (about the shoulder point), x in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_L.moment.y" valueReference="32" description="Moment the left arm exerts on the trunk at its shoulder (about the shoulder point), y in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_L.moment.z" valueReference="33" description="Moment the left arm exerts on the trunk at its shoulder (about the shoulder point), z in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_R.force.x" valueReference="34" description="Force the right arm exerts on the trunk at its shoulder, x in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_R.force.y" valueReference="35" description="Force the right arm exerts on the trunk at its shoulder, y in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_R.force.z" valueReference="36" description="Force the right arm exerts on the trunk at its shoulder, z in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_R.moment.x" valueReference="37" description="Moment the right arm exerts on the trunk at its shoulder (about the shoulder point), x in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_R.moment.y" valueReference="38" description="Moment the right arm exerts on the trunk at its shoulder (about the shoulder point), y in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wrench_R.moment.z" valueReference="39" description="Moment the right arm exerts on the trunk at its shoulder (about the shoulder point), z in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_L1" valueReference="40" description="Angle of joint L1 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_L2" valueReference="41" description="Angle of joint L2 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_L3" valueReference="42" description="Angle of joint L3 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_L4" valueReference="43" description="Angle of joint L4 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_L5" valueReference="44" description="Angle of joint L5 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_L6" valueReference="45" description="Angle of joint L6 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_R1" valueReference="46" description="Angle of joint R1 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_R2" valueReference="47" description="Angle of joint R2 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_R3" valueReference="48" description="Angle of joint R3 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_R4" valueReference="49" description="Angle of joint R4 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_R5" valueReference="50" description="Angle of joint R5 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_R6" valueReference="51" description="Angle of joint R6 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_T1" valueReference="52" description="Angle of joint T1 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q_T2" valueReference="53" description="Angle of joint T2 (DH numbering of Kim &amp; Kim, Table 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="qd_L1" valueReference="54" description="Rate of joint L1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_L2" valueReference="55" description="Rate of joint L2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_L3" valueReference="56" description="Rate of joint L3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_L4" valueReference="57" description="Rate of joint L4" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_L5" valueReference="58" description="Rate of joint L5" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_L6" valueReference="59" description="Rate of joint L6" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_R1" valueReference="60" description="Rate of joint R1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_R2" valueReference="61" description="Rate of joint R2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_R3" valueReference="62" description="Rate of joint R3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_R4" valueReference="63" description="Rate of joint R4" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_R5" valueReference="64" description="Rate of joint R5" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_R6" valueReference="65" description="Rate of joint R6" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_T1" valueReference="66" description="Rate of joint T1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_T2" valueReference="67" description="Rate of joint T2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="tau_L1" valueReference="68" description="Torque of joint L1 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_L2" valueReference="69" description="Torque of joint L2 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_L3" valueReference="70" description="Torque of joint L3 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_L4" valueReference="71" description="Torque of joint L4 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_L5" valueReference="72" description="Torque of joint L5 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_L6" valueReference="73" description="Torque of joint L6 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_R1" valueReference="74" description="Torque of joint R1 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_R2" valueReference="75" description="Torque of joint R2 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_R3" valueReference="76" description="Torque of joint R3 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_R4" valueReference="77" description="Torque of joint R4 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_R5" valueReference="78" description="Torque of joint R5 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_R6" valueReference="79" description="Torque of joint R6 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_T1" valueReference="80" description="Torque of joint T1 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_T2" valueReference="81" description="Torque of joint T2 (on link i from link i-1 about its axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="zmp.planned.x" valueReference="82" description="Planned ZMP, x in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="zmp.planned.y" valueReference="83" description="Planned ZMP, y in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="zmp.actual.x" valueReference="84" description="Actual ZMP with the shoulder wrenches, x in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="zmp.actual.y" valueReference="85" description="Actual ZMP with the shoulder wrenches, y in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="zmp.margin" valueReference="86" description="ZMP stability margin: signed distance of the actual ZMP to the support polygon edge (&gt; 0 inside)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="support_phase" valueReference="87" description="Supporting foot: 1 left, 2 right, 0 both (standing)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="step_phase" valueReference="88" description="Phase of the swinging foot: 1 depart, 2 swing, 3 place, 0 standing" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="foot_L.x" valueReference="89" description="Pose of the left foot base frame: x in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="foot_L.y" valueReference="90" description="Pose of the left foot base frame: y in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="foot_L.z" valueReference="91" description="Pose of the left foot base frame: z in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="foot_L.yaw" valueReference="92" description="Pose of the left foot base frame: yaw in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="foot_L.pitch" valueReference="93" description="Pose of the left foot base frame: pitch in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="foot_R.x" valueReference="94" description="Pose of the right foot base frame: x in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="foot_R.y" valueReference="95" description="Pose of the right foot base frame: y in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="foot_R.z" valueReference="96" description="Pose of the right foot base frame: z in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="foot_R.yaw" valueReference="97" description="Pose of the right foot base frame: yaw in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="foot_R.pitch" valueReference="98" description="Pose of the right foot base frame: pitch in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="hip.x" valueReference="99" description="Pose of the trunk base frame TB (hip): x in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="hip.y" valueReference="100" description="Pose of the trunk base frame TB (hip): y in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="hip.z" valueReference="101" description="Pose of the trunk base frame TB (hip): z in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="hip.yaw" valueReference="102" description="Pose of the trunk base frame TB (hip): yaw in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="grf_L.x" valueReference="103" description="Ground reaction on the left foot, x in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="grf_L.y" valueReference="104" description="Ground reaction on the left foot, y in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="grf_L.z" valueReference="105" description="Ground reaction on the left foot, z in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="grf_R.x" valueReference="106" description="Ground reaction on the right foot, x in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="grf_R.y" valueReference="107" description="Ground reaction on the right foot, y in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="grf_R.z" valueReference="108" description="Ground reaction on the right foot, z in the inertial frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="contact_L.normal_force" valueReference="109" description="Normal force (along the ground normal; &gt; 0 when the ground pushes) of the left foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="contact_L.friction_needed" valueReference="110" description="Friction coefficient the load needs, |f_t| / f_n of the left foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="contact_L.cop.x" valueReference="111" description="Centre of pressure, x in the inertial frame, of the left foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="contact_L.cop.y" valueReference="112" description="Centre of pressure, y in the inertial frame, of the left foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="contact_L.cop_margin" valueReference="113" description="Signed distance of the centre of pressure inside the contact area (&gt; 0 inside; at best 0 on a toe or heel line) of the left foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="contact_R.normal_force" valueReference="114" description="Normal force (along the ground normal; &gt; 0 when the ground pushes) of the right foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="contact_R.friction_needed" valueReference="115" description="Friction coefficient the load needs, |f_t| / f_n of the right foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="contact_R.cop.x" valueReference="116" description="Centre of pressure, x in the inertial frame, of the right foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="contact_R.cop.y" valueReference="117" description="Centre of pressure, y in the inertial frame, of the right foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="contact_R.cop_margin" valueReference="118" description="Signed distance of the centre of pressure inside the contact area (&gt; 0 inside; at best 0 on a toe or heel line) of the right foot (0 while it carries no load)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="contact_feasible" valueReference="119" description="The ground can produce both foot loads at this instant: total and each loaded foot's normal force &gt; 0, friction needed &lt;= friction_coefficient, each centre of pressure inside its foot's contact area (whole sole, or toe/heel line while the foot rotates). The first instant of a run where it is false is logged (logStatusWarning)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_L.acc.x" valueReference="120" description="Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|), of the left shoulder, x in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_L.acc.y" valueReference="121" description="Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|), of the left shoulder, y in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_L.acc.z" valueReference="122" description="Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|), of the left shoulder, z in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_L.omega.x" valueReference="123" description="Angular velocity of the left shoulder, x in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_L.omega.y" valueReference="124" description="Angular velocity of the left shoulder, y in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_L.omega.z" valueReference="125" description="Angular velocity of the left shoulder, z in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_L.alpha.x" valueReference="126" description="Angular acceleration of the left shoulder, x in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_L.alpha.y" valueReference="127" description="Angular acceleration of the left shoulder, y in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_L.alpha.z" valueReference="128" description="Angular acceleration of the left shoulder, z in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_R.acc.x" valueReference="129" description="Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|), of the right shoulder, x in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_R.acc.y" valueReference="130" description="Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|), of the right shoulder, y in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_R.acc.z" valueReference="131" description="Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|), of the right shoulder, z in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_R.omega.x" valueReference="132" description="Angular velocity of the right shoulder, x in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_R.omega.y" valueReference="133" description="Angular velocity of the right shoulder, y in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_R.omega.z" valueReference="134" description="Angular velocity of the right shoulder, z in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_R.alpha.x" valueReference="135" description="Angular acceleration of the right shoulder, x in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_R.alpha.y" valueReference="136" description="Angular acceleration of the right shoulder, y in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <ScalarVariable name="shoulder_R.alpha.z" valueReference="137" description="Angular acceleration of the right shoulder, z in the shoulder frame (for KubirArm's base inputs)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="41" dependencies="" dependenciesKind=""/>
      <Unknown index="42" dependencies="" dependenciesKind=""/>
      <Unknown index="43" dependencies="" dependenciesKind=""/>
      <Unknown index="44" dependencies="" dependenciesKind=""/>
      <Unknown index="45" dependencies="" dependenciesKind=""/>
      <Unknown index="46" dependencies="" dependenciesKind=""/>
      <Unknown index="47" dependencies="" dependenciesKind=""/>
      <Unknown index="48" dependencies="" dependenciesKind=""/>
      <Unknown index="49" dependencies="" dependenciesKind=""/>
      <Unknown index="50" dependencies="" dependenciesKind=""/>
      <Unknown index="51" dependencies="" dependenciesKind=""/>
      <Unknown index="52" dependencies="" dependenciesKind=""/>
      <Unknown index="53" dependencies="" dependenciesKind=""/>
      <Unknown index="54" dependencies="" dependenciesKind=""/>
      <Unknown index="55" dependencies="" dependenciesKind=""/>
      <Unknown index="56" dependencies="" dependenciesKind=""/>
      <Unknown index="57" dependencies="" dependenciesKind=""/>
      <Unknown index="58" dependencies="" dependenciesKind=""/>
      <Unknown index="59" dependencies="" dependenciesKind=""/>
      <Unknown index="60" dependencies="" dependenciesKind=""/>
      <Unknown index="61" dependencies="" dependenciesKind=""/>
      <Unknown index="62" dependencies="" dependenciesKind=""/>
      <Unknown index="63" dependencies="" dependenciesKind=""/>
      <Unknown index="64" dependencies="" dependenciesKind=""/>
      <Unknown index="65" dependencies="" dependenciesKind=""/>
      <Unknown index="66" dependencies="" dependenciesKind=""/>
      <Unknown index="67" dependencies="" dependenciesKind=""/>
      <Unknown index="68" dependencies="" dependenciesKind=""/>
      <Unknown index="69" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="70" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="71" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="72" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="73" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="74" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="75" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="76" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="77" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="78" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="79" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="80" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="81" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="82" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="83" dependencies="" dependenciesKind=""/>
      <Unknown index="84" dependencies="" dependenciesKind=""/>
      <Unknown index="85" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="86" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="87" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="88" dependencies="" dependenciesKind=""/>
      <Unknown index="89" dependencies="" dependenciesKind=""/>
      <Unknown index="90" dependencies="" dependenciesKind=""/>
      <Unknown index="91" dependencies="" dependenciesKind=""/>
      <Unknown index="92" dependencies="" dependenciesKind=""/>
      <Unknown index="93" dependencies="" dependenciesKind=""/>
      <Unknown index="94" dependencies="" dependenciesKind=""/>
      <Unknown index="95" dependencies="" dependenciesKind=""/>
      <Unknown index="96" dependencies="" dependenciesKind=""/>
      <Unknown index="97" dependencies="" dependenciesKind=""/>
      <Unknown index="98" dependencies="" dependenciesKind=""/>
      <Unknown index="99" dependencies="" dependenciesKind=""/>
      <Unknown index="100" dependencies="" dependenciesKind=""/>
      <Unknown index="101" dependencies="" dependenciesKind=""/>
      <Unknown index="102" dependencies="" dependenciesKind=""/>
      <Unknown index="103" dependencies="" dependenciesKind=""/>
      <Unknown index="104" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="105" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="106" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="107" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="108" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="109" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="110" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="111" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="112" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="113" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="114" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="115" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="116" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="117" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="118" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="119" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="120" dependencies="29 30 31 32 33 34 35 36 37 38 39 40" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="121" dependencies="" dependenciesKind=""/>
      <Unknown index="122" dependencies="" dependenciesKind=""/>
      <Unknown index="123" dependencies="" dependenciesKind=""/>
      <Unknown index="124" dependencies="" dependenciesKind=""/>
      <Unknown index="125" dependencies="" dependenciesKind=""/>
      <Unknown index="126" dependencies="" dependenciesKind=""/>
      <Unknown index="127" dependencies="" dependenciesKind=""/>
      <Unknown index="128" dependencies="" dependenciesKind=""/>
      <Unknown index="129" dependencies="" dependenciesKind=""/>
      <Unknown index="130" dependencies="" dependenciesKind=""/>
      <Unknown index="131" dependencies="" dependenciesKind=""/>
      <Unknown index="132" dependencies="" dependenciesKind=""/>
      <Unknown index="133" dependencies="" dependenciesKind=""/>
      <Unknown index="134" dependencies="" dependenciesKind=""/>
      <Unknown index="135" dependencies="" dependenciesKind=""/>
      <Unknown index="136" dependencies="" dependenciesKind=""/>
      <Unknown index="137" dependencies="" dependenciesKind=""/>
      <Unknown index="138" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
