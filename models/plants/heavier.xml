<!--
  Plant variant for identification. Identical to the nominal arm models/two_link.xml (point
  masses m1 = m2 = 0.5 kg at the link tips, each with diaginertia 1e-6 kg m^2; l1 = 1.0 m,
  l2 = 1.4 m; hinge axis 0 -1 0; gravity 9.81 m/s^2 along -z; RK4, 1 ms; contacts disabled;
  joints q1, q2 unlimited; motors tau1, tau2, gear 1, ctrllimited false) EXCEPT:
    - both tip masses +20 % (as mass_plus20.xml): m1 = m2 = 0.6 kg;
    - the 0.2 kg payload of payload.xml: a welded body at the tip of link 2 (pos 1.4 0 0 in
      link2), diaginertia 1e-6 kg m^2;
    - viscous damping 0.5 N m s/rad on both joints (damping.xml);
    - armature 0.05 kg m^2 on both joints (armature.xml).
  No friction: every difference is in the rigid-body model with armature and viscous damping,
  so identification from the nominal file's structure can recover it exactly.

  WHY: the model error a datasheet does not have (heavier links, a payload, motor inertia,
  damping) all at once, with the nominal file about 20 % off in torque; the identification
  tests (tests/runs/identification.rs) are given the nominal file only.
-->
<mujoco model="two_link_paper_heavier">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <joint type="hinge" axis="0 -1 0" limited="false" damping="0.5" armature="0.05" frictionloss="0"/>
  </default>
  <worldbody>
    <light pos="0 -4 3" dir="0 0.8 -0.6"/>
    <geom name="base" type="cylinder" pos="0 0 0" zaxis="0 1 0" size="0.06 0.04" rgba="0.3 0.3 0.3 1"/>
    <body name="link1" pos="0 0 0">
      <joint name="q1"/>
      <inertial pos="1.0 0 0" mass="0.6" diaginertia="1e-6 1e-6 1e-6"/>
      <geom name="link1" type="capsule" fromto="0 0 0 1.0 0 0" size="0.03" rgba="0.2 0.5 0.8 1"/>
      <geom name="mass1" type="sphere" pos="1.0 0 0" size="0.06" rgba="0.8 0.3 0.2 1"/>
      <body name="link2" pos="1.0 0 0">
        <joint name="q2"/>
        <inertial pos="1.4 0 0" mass="0.6" diaginertia="1e-6 1e-6 1e-6"/>
        <geom name="link2" type="capsule" fromto="0 0 0 1.4 0 0" size="0.025" rgba="0.2 0.7 0.5 1"/>
        <geom name="mass2" type="sphere" pos="1.4 0 0" size="0.06" rgba="0.8 0.3 0.2 1"/>
        <body name="payload" pos="1.4 0 0">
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
