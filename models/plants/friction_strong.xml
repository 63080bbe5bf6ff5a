<!--
  Plant variant for robustness tests. Identical to the nominal arm models/two_link.xml (the
  arm the controller's model assumes: point masses m1 = m2 = 0.5 kg at the link tips, each with
  diaginertia 1e-6 kg m^2; l1 = 1.0 m, l2 = 1.4 m; hinge axis 0 -1 0, motion in the x-z plane;
  gravity 9.81 m/s^2 along -z; RK4, timestep 1 ms; contacts disabled; joints q1, q2 unlimited;
  motors tau1 -> q1 and tau2 -> q2, gear 1, ctrllimited false) EXCEPT for what is listed below.
  Joint names, angle conventions, actuators and everything not listed are unchanged, so the same
  controller drives this file without modification. The geoms stay visual only (no mass, since
  inertiafromgeom is false, and no contacts).

  DIFFERENCE: Coulomb (dry) joint friction, frictionloss 5 N m on both joints (nominal 0).

  MuJoCo note: frictionloss is not a force law but a friction constraint (one row per joint,
  efc type mjCNSTR_FRICTION_DOF) solved by the constraint solver, with the joint's default
  solreffriction/solimpfriction (0.02 1 / 0.9 0.95 0.001 0.5 2). The friction torque is bounded
  by the frictionloss value and opposes motion; near zero velocity it acts like regularised
  stiction (sticking with slight creep under load), not an ideal discontinuous Coulomb law:
  hanging at rest with 0.5 N m applied to both joints, the joints creep at about 1e-3 and
  3e-3 rad/s instead of staying fixed, in friction.xml and friction_strong.xml alike (below
  the limit the creep is set by the constraint softness, not by the frictionloss value).
  <flag contact="disable"/> does not remove it (contacts are a different constraint type);
  disabling the frictionloss flag, or all constraints, would.

  WHY: five times friction.xml. 5 N m is of the order of the static gravity torque at joint 2
  (6.87 N m with the arm horizontal) and about 30 % of that at joint 1 (16.68 N m), so the
  arm sticks over whole parts of slow or reversing trajectories and the controller must build
  up large torque before it moves; stick-slip and limit cycles are likely with integral action.
-->
<mujoco model="two_link_paper_friction_strong">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <joint type="hinge" axis="0 -1 0" limited="false" damping="0" armature="0" frictionloss="5"/>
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
