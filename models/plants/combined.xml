<!--
  Plant variant for robustness tests. Identical to the nominal arm models/two_link.xml (the
  arm the controller's model assumes: point masses m1 = m2 = 0.5 kg at the link tips, each with
  diaginertia 1e-6 kg m^2; l1 = 1.0 m, l2 = 1.4 m; hinge axis 0 -1 0, motion in the x-z plane;
  gravity 9.81 m/s^2 along -z; RK4, timestep 1 ms; contacts disabled; joints q1, q2 unlimited;
  motors tau1 -> q1 and tau2 -> q2, gear 1, ctrllimited false) EXCEPT for what is listed below.
  Joint names, angle conventions, actuators and everything not listed are unchanged, so the same
  controller drives this file without modification. The geoms stay visual only (no mass, since
  inertiafromgeom is false, and no contacts).

  DIFFERENCE: the standard (not the strong) variants of this directory, all at once:
    - distributed mass (as distributed.xml) with masses +20 % (as mass_plus20.xml) applied to
      the distributed links: each link is a uniform rod of 0.6 kg, explicit <inertial>:
        link 1: mass 0.6 kg, com 0.5 m, Iyy = Izz = 0.6 x 1.0^2 / 12 = 0.05 kg m^2,
        link 2: mass 0.6 kg, com 0.7 m, Iyy = Izz = 0.6 x 1.4^2 / 12 = 0.098 kg m^2,
        axial Ixx = 1e-6 kg m^2 (MuJoCo needs it non-zero; no effect about the y hinge);
    - the 0.2 kg payload of payload.xml: a separate jointless (welded) body at the tip of
      link 2 (pos 1.4 0 0 in link2), mass 0.2 kg, diaginertia 1e-6 kg m^2;
    - viscous damping 0.5 N m s/rad on both joints (damping.xml);
    - frictionloss 1 N m on both joints (friction.xml; a MuJoCo friction constraint, which
      <flag contact="disable"/> does not remove);
    - armature 0.05 kg m^2 on both joints (armature.xml).
  Not included: mass_minus20 and mass_double (they exclude mass_plus20) and the strong
  damping/friction variants. The tip spheres are removed (no point masses there); the payload
  has a visual box. Total mass 1.4 kg.

  WHY: a real arm differs from its model in all these ways at once. The errors partly cancel
  (distributed mass lowers inertia and gravity, the +20 % and the payload raise them) and
  partly add (damping, friction and armature are all unmodelled), so this is the realistic
  overall test; the single-effect files tell which effect a failure here comes from.
-->
<mujoco model="two_link_paper_combined">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <joint type="hinge" axis="0 -1 0" limited="false" damping="0.5" armature="0.05" frictionloss="1"/>
  </default>
  <worldbody>
    <light pos="0 -4 3" dir="0 0.8 -0.6"/>
    <geom name="base" type="cylinder" pos="0 0 0" zaxis="0 1 0" size="0.06 0.04" rgba="0.3 0.3 0.3 1"/>
    <body name="link1" pos="0 0 0">
      <joint name="q1"/>
      <inertial pos="0.5 0 0" mass="0.6" diaginertia="1e-6 0.05 0.05"/>
      <geom name="link1" type="capsule" fromto="0 0 0 1.0 0 0" size="0.03" rgba="0.2 0.5 0.8 1"/>
      <body name="link2" pos="1.0 0 0">
        <joint name="q2"/>
        <inertial pos="0.7 0 0" mass="0.6" diaginertia="1e-6 0.098 0.098"/>
        <geom name="link2" type="capsule" fromto="0 0 0 1.4 0 0" size="0.025" rgba="0.2 0.7 0.5 1"/>
        <body name="payload" pos="1.4 0 0">
          <!-- no joint: welded to link2 -->
          <inertial pos="0 0 0" mass="0.2" diaginertia="1e-6 1e-6 1e-6"/>
          <geom name="payload" type="box" size="0.05 0.05 0.05" rgba="0.9 0.8 0.1 1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="tau1" joint="q1" gear="1" ctrllimited="false"/>
    <motor name="tau2" joint="q2" gear="1" ctrllimited="false"/>
  </actuator>
</mujoco>
