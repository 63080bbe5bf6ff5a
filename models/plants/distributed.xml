<!--
  Plant variant for robustness tests. Identical to the nominal arm models/two_link.xml (the
  arm the controller's model assumes: point masses m1 = m2 = 0.5 kg at the link tips, each with
  diaginertia 1e-6 kg m^2; l1 = 1.0 m, l2 = 1.4 m; hinge axis 0 -1 0, motion in the x-z plane;
  gravity 9.81 m/s^2 along -z; RK4, timestep 1 ms; contacts disabled; joints q1, q2 unlimited;
  motors tau1 -> q1 and tau2 -> q2, gear 1, ctrllimited false) EXCEPT for what is listed below.
  Joint names, angle conventions, actuators and everything not listed are unchanged, so the same
  controller drives this file without modification. The geoms stay visual only (no mass, since
  inertiafromgeom is false, and no contacts).

  DIFFERENCE: distributed instead of point masses. Each link's 0.5 kg is spread uniformly
  along the link as a thin uniform rod, given by an explicit <inertial> (exact, no geom
  approximation):
    link 1: mass 0.5 kg, centre of mass at 0.5 m (mid-link), inertia about the centre
            Iyy = Izz = m L^2 / 12 = 0.5 x 1.0^2 / 12 = 0.041666666666666667 kg m^2;
    link 2: mass 0.5 kg, centre of mass at 0.7 m (mid-link), inertia about the centre
            Iyy = Izz = m L^2 / 12 = 0.5 x 1.4^2 / 12 = 0.081666666666666667 kg m^2.
  Iyy (about the hinge axis) is the one that matters; Izz is the other transverse axis; the
  axial Ixx of a thin rod is zero and is set to 1e-6 kg m^2 because MuJoCo rejects a zero
  inertia (it has no effect: the hinge axis is y). Total mass unchanged (1.0 kg). The tip
  spheres of the nominal file are removed because there is no mass there any more.

  WHY: the largest structural mismatch in the set, the kind you get when the model's
  point-mass idealisation of a real arm is wrong. Same total mass, but the nominal model
  overestimates the first mass moments (gravity) and second moments (inertia) considerably:
  gravity moment at joint 1 (arm straight): 0.5 x 0.5 + 0.5 x 1.7 = 1.10 kg m true versus
  0.5 x 1.0 + 0.5 x 2.4 = 1.70 kg m modelled; at joint 2: 0.5 x 0.7 = 0.35 kg m versus 0.70;
  M22: 0.5 x 1.4^2 / 3 = 0.327 kg m^2 true versus 0.98 modelled (a factor of 3).
-->
<mujoco model="two_link_paper_distributed">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <joint type="hinge" axis="0 -1 0" limited="false" damping="0" armature="0" frictionloss="0"/>
  </default>
  <worldbody>
    <light pos="0 -4 3" dir="0 0.8 -0.6"/>
    <geom name="base" type="cylinder" pos="0 0 0" zaxis="0 1 0" size="0.06 0.04" rgba="0.3 0.3 0.3 1"/>
    <body name="link1" pos="0 0 0">
      <joint name="q1"/>
      <inertial pos="0.5 0 0" mass="0.5" diaginertia="1e-6 0.041666666666666667 0.041666666666666667"/>
      <geom name="link1" type="capsule" fromto="0 0 0 1.0 0 0" size="0.03" rgba="0.2 0.5 0.8 1"/>
      <body name="link2" pos="1.0 0 0">
        <joint name="q2"/>
        <inertial pos="0.7 0 0" mass="0.5" diaginertia="1e-6 0.081666666666666667 0.081666666666666667"/>
        <geom name="link2" type="capsule" fromto="0 0 0 1.4 0 0" size="0.025" rgba="0.2 0.7 0.5 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="tau1" joint="q1" gear="1" ctrllimited="false"/>
    <motor name="tau2" joint="q2" gear="1" ctrllimited="false"/>
  </actuator>
</mujoco>
