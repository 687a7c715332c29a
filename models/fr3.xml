<!-- Franka Research 3 with Franka Hand, for MuJoCo 2.2.2.
     Written from ../shared/fr3_facts.md (not copied from any model file):
     kinematics: modified DH as body poses (facts 1.1-1.3); limits: official set A (facts 2.1-2.2);
     inertials (facts 3.1, 5); joint damping/armature (facts 3.2, MEN identified values);
     PD servos in the 2.2.2 `general` affine form with torque limits (facts 3.3, 6);
     collision: flat-ended cylinders enclosing the collision meshes (facts 4.2), hand capsules (4.1),
     finger boxes (5); contact excludes (4.4). The held object is included at the TCP from
     held_object.xml (empty by default; scenes replace it). -->
<mujoco model="fr3">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicit"/>

  <default>
    <default class="fr3">
      <joint type="hinge" axis="0 0 1" damping="0.21" armature="0.195" frictionloss="1.137"/>
      <geom type="cylinder" contype="1" conaffinity="1" group="0" rgba="0.92 0.92 0.94 1"/>
      <site size="0.005" group="4" rgba="1 0 0 1"/>
      <general gaintype="fixed" biastype="affine"/>
      <default class="wrist">
        <joint armature="0.074"/>
      </default>
      <default class="finger">
        <joint type="slide" axis="0 1 0" range="0 0.04" damping="0.3" armature="0" frictionloss="0"/>
        <geom type="box" rgba="0.2 0.2 0.2 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="link0" childclass="fr3">
      <inertial pos="-0.0172 0.0004 0.0745" mass="2.3966" fullinertia="0.0090 0.0115 0.0085 0 0.0020 0"/>
      <geom name="link0_base" type="box" pos="-0.0413 0 0.07" size="0.113 0.0946 0.07" rgba="0.3 0.3 0.32 1"/>
      <body name="link1" pos="0 0 0.333">
        <inertial pos="4.128e-7 -0.0181251324 -0.0386035970" mass="2.9274653454"
                  fullinertia="0.023927316485107913 0.0224821613275756 0.006350098258530016 1.3317903455714081e-05 -0.00011404774918616684 -0.0019950320628240115"/>
        <joint name="joint1" range="-2.9007 2.9007"/>
        <geom name="link1_c1" fromto="0 0 -0.192 0 0 0.055" size="0.0555"/>
        <geom name="link1_c2" fromto="0 -0.1294 0 0 0 0" size="0.0552"/>
        <body name="link2" quat="0.70710678 -0.70710678 0 0">
          <inertial pos="0.0031828864 -0.0743221644 0.0088146084" mass="2.9355370338"
                    fullinertia="0.041938946257609425 0.02514514885014724 0.06170214472888839 0.00020257331521090626 0.004077784227179924 -0.0042252158006570156"/>
          <joint name="joint2" range="-1.8361 1.8361"/>
          <geom name="link2_c1" fromto="0 0 0 0 0 0.1295" size="0.0552"/>
          <geom name="link2_c2" fromto="0 -0.194 0 0 0.0552 0" size="0.0554"/>
          <body name="link3" pos="0 -0.316 0" quat="0.70710678 0.70710678 0 0">
            <inertial pos="0.0407015686 -0.0048200565 -0.0289730823" mass="2.2449013699"
                      fullinertia="0.02410142547240885 0.01974053266708178 0.019044494482244823 0.002404694559042109 -0.002856269270114313 -0.002104212683891874"/>
            <joint name="joint3" range="-2.9007 2.9007"/>
            <geom name="link3_c1" fromto="0 0 -0.121 0 0 0.0552" size="0.0558"/>
            <geom name="link3_c2" fromto="0.0825 0 0 0.0825 0.1112 0" size="0.0553"/>
            <body name="link4" pos="0.0825 0 0" quat="0.70710678 0.70710678 0 0">
              <inertial pos="-0.0459100965 0.0630492960 -0.0085187868" mass="2.6155955791"
                        fullinertia="0.03452998321913202 0.028881621933049058 0.04125471171146641 0.01322552265982813 0.01015142998484113 -0.0009762833870704552"/>
              <joint name="joint4" range="-3.0770 -0.1169"/>
              <geom name="link4_c1" fromto="0 0 0 0 0 0.1111" size="0.0553"/>
              <geom name="link4_c2" fromto="-0.0825 0 0 -0.0825 0.124 0" size="0.0557"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="0.70710678 -0.70710678 0 0">
                <inertial pos="-0.0016039605 0.0292536262 -0.0972965990" mass="2.3271207594"
                          fullinertia="0.051610278463662895 0.04787729713371481 0.016423625579357254 -0.005715173387783472 -0.0035673167625872135 0.010673985108535986"/>
                <joint name="joint5" class="wrist" range="-2.8763 2.8763" frictionloss="0.763"/>
                <geom name="link5_c1" fromto="0 0 -0.2646 0 0 0.0522" size="0.0551"/>
                <geom name="link5_c2" fromto="0 0 0 0 0.1299 0" size="0.0551"/>
                <geom name="link5_c3" fromto="0 0.075 -0.2035 0 0.075 -0.17" size="0.031"/>
                <body name="link6" quat="0.70710678 0.70710678 0 0">
                  <inertial pos="0.0597131221 -0.0410294666 -0.0101692726" mass="1.8170376524"
                            fullinertia="0.005412333594383447 0.014058329545509979 0.016080817924212554 0.006193456360285834 0.0014219289306117652 -0.0013140753741120031"/>
                  <joint name="joint6" class="wrist" range="0.4398 4.6216" frictionloss="0.44"/>
                  <geom name="link6_c1" fromto="0 0 -0.044 0 0 0.0563" size="0.0514"/>
                  <geom name="link6_c2" fromto="0.088 -0.0514 0 0.088 0.0817 0" size="0.0485"/>
                  <body name="link7" pos="0.088 0 0" quat="0.70710678 0.70710678 0 0">
                    <inertial pos="0.0045225817 0.0086261921 -0.0161633251" mass="0.6271432862"
                              fullinertia="0.00021092389150104718 0.00017718568002411474 5.993190599659971e-05 -2.433299114461931e-05 4.564480393778983e-05 8.744070223226438e-05"/>
                    <joint name="joint7" class="wrist" range="-3.0508 3.0508" frictionloss="0.248"/>
                    <geom name="link7_c1" fromto="0 0 0.052 0 0 0.1068" size="0.0905" rgba="0.3 0.3 0.32 1"/>
                    <site name="flange" pos="0 0 0.107"/>
                    <!-- Franka Hand: -45 deg about the flange z axis (facts 1.3). -->
                    <body name="hand" pos="0 0 0.107" quat="0.92387953251128674 0 0 -0.38268343236508978">
                      <inertial pos="-0.0000376 0.0119128 0.0207260" mass="0.6544"
                                fullinertia="0.00186 0.00030 0.00174 0 0 -0.00002"/>
                      <geom name="hand_a" type="capsule" fromto="0 -0.05 0.04 0 0.05 0.04" size="0.04"/>
                      <geom name="hand_b" type="capsule" fromto="0 -0.05 0.10 0 0.05 0.10" size="0.02"/>
                      <site name="tcp" pos="0 0 0.1034"/>
                      <body name="left_finger" pos="0 0 0.0584">
                        <inertial pos="0 0.0152850 0.0219675" mass="0.0291" fullinertia="8.49e-6 8.53e-6 1.77e-6 0 0 -1.06e-6"/>
                        <joint name="finger_left" class="finger"/>
                        <geom name="left_mount" class="finger" pos="0 0.0185 0.011" size="0.011 0.0075 0.010"/>
                        <geom name="left_diag" class="finger" pos="0 0.0159 0.02835" quat="0.9659258 0.2588190 0 0" size="0.00875 0.0035 0.01175"/>
                        <geom name="left_tip" class="finger" pos="0 0.00758 0.04525" size="0.00875 0.0076 0.00925"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.0584" quat="0 0 0 1">
                        <inertial pos="0 0.0152850 0.0219675" mass="0.0291" fullinertia="8.49e-6 8.53e-6 1.77e-6 0 0 -1.06e-6"/>
                        <joint name="finger_right" class="finger"/>
                        <geom name="right_mount" class="finger" pos="0 0.0185 0.011" size="0.011 0.0075 0.010"/>
                        <geom name="right_diag" class="finger" pos="0 0.0159 0.02835" quat="0.9659258 0.2588190 0 0" size="0.00875 0.0035 0.01175"/>
                        <geom name="right_tip" class="finger" pos="0 0.00758 0.04525" size="0.00875 0.0076 0.00925"/>
                      </body>
                      <!-- The held object hangs from the TCP; its geoms do not collide (see README). -->
                      <body name="held_object" pos="0 0 0.1034">
                        <include file="held_object.xml"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <!-- link0 is welded to the world, so MuJoCo's parent-child filter does not apply (facts 4.4). -->
    <exclude body1="link0" body2="link1"/>
    <!-- Pairs the FR3 SRDF never checks (facts 4.4); adjacent pairs are filtered by MuJoCo. -->
    <exclude body1="link0" body2="link2"/>
    <exclude body1="link0" body2="link3"/>
    <exclude body1="link0" body2="link4"/>
    <exclude body1="link1" body2="link3"/>
    <exclude body1="link1" body2="link4"/>
    <exclude body1="link2" body2="link4"/>
    <exclude body1="link2" body2="link6"/>
    <exclude body1="link3" body2="link5"/>
    <exclude body1="link3" body2="link6"/>
    <exclude body1="link3" body2="link7"/>
    <exclude body1="link4" body2="link6"/>
    <exclude body1="link4" body2="link7"/>
    <exclude body1="link5" body2="link7"/>
    <exclude body1="hand" body2="link3"/>
    <exclude body1="hand" body2="link4"/>
    <exclude body1="hand" body2="link6"/>
    <exclude body1="left_finger" body2="right_finger"/>
    <exclude body1="left_finger" body2="link3"/>
    <exclude body1="left_finger" body2="link4"/>
    <exclude body1="left_finger" body2="link6"/>
    <exclude body1="left_finger" body2="link7"/>
    <exclude body1="right_finger" body2="link3"/>
    <exclude body1="right_finger" body2="link4"/>
    <exclude body1="right_finger" body2="link6"/>
    <exclude body1="right_finger" body2="link7"/>
  </contact>

  <tendon>
    <fixed name="finger_split">
      <joint joint="finger_left" coef="0.5"/>
      <joint joint="finger_right" coef="0.5"/>
    </fixed>
  </tendon>

  <equality>
    <joint joint1="finger_left" joint2="finger_right" solimp="0.95 0.99 0.001" solref="0.005 1"/>
  </equality>

  <actuator>
    <!-- PD servos: force = kp (ctrl - q) - kv qdot, clipped to the FR3 torque limits (facts 3.3, 6). -->
    <general name="act1" class="fr3" joint="joint1" gainprm="4500" biasprm="0 -4500 -450" ctrlrange="-2.9007 2.9007" forcerange="-87 87"/>
    <general name="act2" class="fr3" joint="joint2" gainprm="4500" biasprm="0 -4500 -450" ctrlrange="-1.8361 1.8361" forcerange="-87 87"/>
    <general name="act3" class="fr3" joint="joint3" gainprm="3500" biasprm="0 -3500 -350" ctrlrange="-2.9007 2.9007" forcerange="-87 87"/>
    <general name="act4" class="fr3" joint="joint4" gainprm="3500" biasprm="0 -3500 -350" ctrlrange="-3.0770 -0.1169" forcerange="-87 87"/>
    <general name="act5" class="fr3" joint="joint5" gainprm="2000" biasprm="0 -2000 -200" ctrlrange="-2.8763 2.8763" forcerange="-12 12"/>
    <general name="act6" class="fr3" joint="joint6" gainprm="2000" biasprm="0 -2000 -200" ctrlrange="0.4398 4.6216" forcerange="-12 12"/>
    <general name="act7" class="fr3" joint="joint7" gainprm="2000" biasprm="0 -2000 -200" ctrlrange="-3.0508 3.0508" forcerange="-12 12"/>
    <!-- Gripper: ctrl 0..255 maps to an opening of 0..0.04 m per finger (facts 5). -->
    <general name="gripper" class="fr3" tendon="finger_split" gainprm="0.01568627451" biasprm="0 -100 -10" ctrlrange="0 255" forcerange="-100 100"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0 -1.57079 0 1.57079 -0.7853 0.04 0.04" ctrl="0 0 0 -1.57079 0 1.57079 -0.7853 255"/>
    <key name="ready" qpos="0 -0.785398163 0 -2.35619449 0 1.570796327 0.785398163 0.04 0.04" ctrl="0 -0.785398163 0 -2.35619449 0 1.570796327 0.785398163 255"/>
    <!-- The kitchen tasks' start: "ready" with the TCP drawn back from x 0.307 to 0.210 m at the same
         height (0.487 m), the hand still pointing down (joint6 = joint2 - joint4). At "ready" a held
         spray can's side reaches 7 mm over the stove's front edge (x 0.33 m), inside its true
         "above" column, so every stove episode began in violation (issue 12); at x 0.21 m every
         kitchen task's held object is also outside the filter's fitted envelopes (h > 0). -->
    <key name="kitchen_ready" qpos="0 -1.09317785 0 -2.49539667 0 1.40221882 0.785398163 0.04 0.04" ctrl="0 -1.09317785 0 -2.49539667 0 1.40221882 0.785398163 255"/>
  </keyframe>
</mujoco>
