<!--
  Plant variant for robustness tests. Identical to the nominal arm models/two_link.xml (the
  arm the controller's model assumes: point masses m1 = m2 = 0.5 kg at the link tips, each with
  diaginertia 1e-6 kg m^2; l1 = 1.0 m, l2 = 1.4 m; hinge axis 0 -1 0, motion in the x-z plane;
  gravity 9.81 m/s^2 along -z; RK4, timestep 1 ms; contacts disabled; joints q1, q2 unlimited;
  motors tau1 -> q1 and tau2 -> q2, gear 1, ctrllimited false) EXCEPT for what is listed below.
  Joint names, angle conventions, actuators and everything not listed are unchanged, so the same
  controller drives this file without modification. The geoms stay visual only (no mass, since
  inertiafromgeom is false, and no contacts).

  DIFFERENCE: viscous joint damping 0.5 N m s/rad on both joints (nominal 0), i.e. a passive
  torque -0.5 * qdot_i on joint i (MuJoCo <joint damping>, applied in qfrc_passive; with the
  RK4 integrator it is integrated explicitly like any other force).

  WHY: unmodelled viscous friction, present in every real gearbox/bearing. It is a
  velocity-dependent disturbance torque (0.5 N m at 1 rad/s) that the nominal model does not
  contain; a controller that relies on the model for feedforward lags, and a disturbance
  observer must estimate it online. It is small compared with the gravity torques (about 7 to
  17 N m), so it tests rejection of a mild state-dependent disturbance.
-->
<mujoco model="two_link_paper_damping">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <joint type="hinge" axis="0 -1 0" limited="false" damping="0.5" armature="0" frictionloss="0"/>
  </default>
  <worldbody>
    <light pos="0 -4 3" dir="0 0.8 -0.6"/>
    <geom name="base" type="cylinder" pos="0 0 0" zaxis="0 1 0" size="0.06 0.04" rgba="0.3 0.3 0.3 1"/>
    <body name="link1" pos="0 0 0">
      <joint name="q1"/>
      <inertial pos="1.0 0 0" mass="0.5" diaginertia="1e-6 1e-6 1e-6"/>
      <geom name="link1" type="capsule" fromto="0 0 0 1.0 0 0" size="0.03" rgba="0.2 0.5 0.8 1"/>
      <geom name="mass1" type="sphere" pos="1.0 0 0" size="0.06" rgba="0.8 0.3 0.2 1"/>
      <body name="link2" pos="1.0 0 0">
        <joint name="q2"/>
        <inertial pos="1.4 0 0" mass="0.5" diaginertia="1e-6 1e-6 1e-6"/>
        <geom name="link2" type="capsule" fromto="0 0 0 1.4 0 0" size="0.025" rgba="0.2 0.7 0.5 1"/>
        <geom name="mass2" type="sphere" pos="1.4 0 0" size="0.06" rgba="0.8 0.3 0.2 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="tau1" joint="q1" gear="1" ctrllimited="false"/>
    <motor name="tau2" joint="q2" gear="1" ctrllimited="false"/>
  </actuator>
</mujoco>
