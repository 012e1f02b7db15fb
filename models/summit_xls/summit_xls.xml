<?xml version="1.0"?>
<!-- Summit XL Steel with mecanum wheels of 12 rollers each, from JunHeonYoon/mujoco_mecanum
     (robots/summit_xl_description/assets/summit_xls.urdf.xml and summit_xls_actuator.xml, commit 4d0fb46,
     MIT License: see LICENSE here; the body and the inertials follow Robotnik's summit_xl_description, BSD).
     Kept as written: bodies, names, joints, inertials, the collision cylinders and roller spheres with their bits
     (contype 1, conaffinity 0), the roller hinges' axes, the wheels' torque limit (the motors' ctrlrange +-10 N m).
     Changed, and why (models/summit_xls/README.md): the chassis collision mesh is its bounding box in the base frame
     and the visual meshes are left out (their STL files are not shipped); the roller hinges' damping 0.1 is 0 (free
     rollers); the torque motors are velocity actuators with the author's own wheel speed loop (summit_test.py:
     torque = 200 (target - speed), clipped at +-10 N m), as omnisim commands wheel speeds; integrator implicitfast
     (that loop, kv 200 on 0.052 kg m2, is beyond Euler's stability at 2 ms). -->
<mujoco model="summit_xls">
    <compiler angle="radian" autolimits="true"/>
    <option integrator="implicitfast"/>

    <worldbody>

    <!-- Summit XL Steel -->
    <body name="base_footprint" pos="0 0 -0.009">
        <joint type="free" stiffness="0" damping="0" frictionloss="0" armature="0"/>
        
        <!-- BASE_LINK -->
        <body name="base" pos="0 0 0.127">
            <inertial pos="0 0 0" quat="1 0 0 0" mass="125.0" diaginertia="1.391 6.853 6.125" />
            <geom type="box" pos="0 0 0.160572" size="0.3595 0.289305 0.221052" rgba="0 0 0 1" contype="1" conaffinity="0" group="1"/>

        <!-- Wheels -->
        <body name="front_right_wheel_intermediate_link" pos="0.2225 -0.2045 0">
            <inertial pos="0 0 0" quat="0.707107 0 0 0.707107" mass="6.5" diaginertia="0.0524193 0.0303095 0.0303095" />
            <joint name="front_right_wheel_rolling_joint" pos="0 0 0" axis="0 1 0" />
            <geom size="0.120 0.0435" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.2 0.2 0.2 0.5" contype="1" conaffinity="0" group="3" />

            <body name="front_right_roller_0_link" pos="0.04385159698893431 0.0 0.011749999999999998">
                <joint name="front_right_slipping_0_joint" type="hinge" pos="0 0 0" axis="-0.006296806022131382 0.0435 0.023499999999999997" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_right_roller_1_link" pos="0.03210159698893431 0.0 0.032101596988934306">
                <joint name="front_right_slipping_1_joint" type="hinge" pos="0 0 0" axis="-0.01720319397786861 0.0435 0.017203193977868615" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_right_roller_2_link" pos="0.011750000000000005 0.0 0.0438515969889343">
                <joint name="front_right_slipping_2_joint" type="hinge" pos="0 0 0" axis="-0.023500000000000004 0.0435 0.006296806022131389" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_right_roller_3_link" pos="-0.011749999999999993 0.0 0.04385159698893431">
                <joint name="front_right_slipping_3_joint" type="hinge" pos="0 0 0" axis="-0.023499999999999993 0.0435 -0.006296806022131382" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_right_roller_4_link" pos="-0.0321015969889343 0.0 0.03210159698893432">
                <joint name="front_right_slipping_4_joint" type="hinge" pos="0 0 0" axis="-0.01720319397786862 0.0435 -0.0172031939778686" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_right_roller_5_link" pos="-0.0438515969889343 0.0 0.011750000000000012">
                <joint name="front_right_slipping_5_joint" type="hinge" pos="0 0 0" axis="-0.006296806022131389 0.0435 -0.02350000000000001" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_right_roller_6_link" pos="-0.043851596988934316 0.0 -0.011749999999999991">
                <joint name="front_right_slipping_6_joint" type="hinge" pos="0 0 0" axis="0.006296806022131375 0.0435 -0.023499999999999993" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_right_roller_7_link" pos="-0.03210159698893432 0.0 -0.03210159698893429">
                <joint name="front_right_slipping_7_joint" type="hinge" pos="0 0 0" axis="0.017203193977868604 0.0435 -0.017203193977868618" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_right_roller_8_link" pos="-0.011750000000000014 0.0 -0.0438515969889343">
                <joint name="front_right_slipping_8_joint" type="hinge" pos="0 0 0" axis="0.023500000000000014 0.0435 -0.006296806022131396" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_right_roller_9_link" pos="0.01174999999999998 0.0 -0.043851596988934316">
                <joint name="front_right_slipping_9_joint" type="hinge" pos="0 0 0" axis="0.023499999999999976 0.0435 0.006296806022131368" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_right_roller_10_link" pos="0.032101596988934285 0.0 -0.032101596988934326">
                <joint name="front_right_slipping_10_joint" type="hinge" pos="0 0 0" axis="0.017203193977868635 0.0435 0.01720319397786861" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_right_roller_11_link" pos="0.0438515969889343 0.0 -0.01175000000000001">
                <joint name="front_right_slipping_11_joint" type="hinge" pos="0 0 0" axis="0.006296806022131396 0.0435 0.02350000000000002" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>
        </body>

        <body name="front_left_wheel_intermediate_link" pos="0.2225 0.2045 0">
            <inertial pos="0 0 0" quat="0.707107 0 0 0.707107" mass="6.5" diaginertia="0.0524193 0.0303095 0.0303095" />
            <joint name="front_left_wheel_rolling_joint" pos="0 0 0" axis="0 1 0" />
            <geom size="0.120 0.0435" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.2 0.2 0.2 0.5" contype="1" conaffinity="0" group="3"/>

            <body name="front_left_roller_0_link" pos="0.0438515969889343 0.0 -0.01175000000000001">
                <joint name="front_left_slipping_0_joint" type="hinge" pos="0 0 0" axis="-0.006296806022131396 0.0435 -0.02350000000000002" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_left_roller_1_link" pos="0.04385159698893431 0.0 0.011749999999999998">
                <joint name="front_left_slipping_1_joint" type="hinge" pos="0 0 0" axis="0.006296806022131382 0.0435 -0.023499999999999997" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_left_roller_2_link" pos="0.03210159698893431 0.0 0.032101596988934306">
                <joint name="front_left_slipping_2_joint" type="hinge" pos="0 0 0" axis="0.01720319397786861 0.0435 -0.017203193977868615" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_left_roller_3_link" pos="0.011750000000000005 0.0 0.0438515969889343">
                <joint name="front_left_slipping_3_joint" type="hinge" pos="0 0 0" axis="0.023500000000000004 0.0435 -0.006296806022131389" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_left_roller_4_link" pos="-0.011749999999999993 0.0 0.04385159698893431">
                <joint name="front_left_slipping_4_joint" type="hinge" pos="0 0 0" axis="0.023499999999999993 0.0435 0.006296806022131382" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_left_roller_5_link" pos="-0.0321015969889343 0.0 0.03210159698893432">
                <joint name="front_left_slipping_5_joint" type="hinge" pos="0 0 0" axis="0.01720319397786862 0.0435 0.0172031939778686" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_left_roller_6_link" pos="-0.0438515969889343 0.0 0.01175000000000001">
                <joint name="front_left_slipping_6_joint" type="hinge" pos="0 0 0" axis="0.006296806022131389 0.0435 0.02350000000000001" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_left_roller_7_link" pos="-0.043851596988934316 0.0 -0.01174999999999999">
                <joint name="front_left_slipping_7_joint" type="hinge" pos="0 0 0" axis="-0.006296806022131375 0.0435 0.023499999999999993" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_left_roller_8_link" pos="-0.03210159698893432 0.0 -0.03210159698893429">
                <joint name="front_left_slipping_8_joint" type="hinge" pos="0 0 0" axis="-0.017203193977868604 0.0435 0.017203193977868618" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_left_roller_9_link" pos="-0.011750000000000016 0.0 -0.0438515969889343">
                <joint name="front_left_slipping_9_joint" type="hinge" pos="0 0 0" axis="-0.023500000000000014 0.0435 0.006296806022131396" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_left_roller_10_link" pos="0.011749999999999981 0.0 -0.043851596988934316">
                <joint name="front_left_slipping_10_joint" type="hinge" pos="0 0 0" axis="-0.023499999999999976 0.0435 -0.006296806022131368" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="front_left_roller_11_link" pos="0.032101596988934285 0.0 -0.032101596988934326">
                <joint name="front_left_slipping_11_joint" type="hinge" pos="0 0 0" axis="-0.017203193977868635 0.0435 -0.01720319397786861" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>
        </body>

        <body name="back_right_wheel_intermediate_link" pos="-0.2225 -0.2045 0">
            <inertial pos="0 0 0" quat="0.707107 0 0 0.707107" mass="6.5" diaginertia="0.0524193 0.0303095 0.0303095" />
            <joint name="back_right_wheel_rolling_joint" pos="0 0 0" axis="0 1 0" />
            <geom size="0.120 0.0435" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.2 0.2 0.2 0.5" contype="1" conaffinity="0" group="3"/>

            <body name="back_right_roller_0_link" pos="0.0438515969889343 0.0 -0.01175000000000001">
                <joint name="back_right_slipping_0_joint" type="hinge" pos="0 0 0" axis="-0.006296806022131396 0.0435 -0.02350000000000002" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_right_roller_1_link" pos="0.04385159698893431 0.0 0.011749999999999998">
                <joint name="back_right_slipping_1_joint" type="hinge" pos="0 0 0" axis="0.006296806022131382 0.0435 -0.023499999999999997" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_right_roller_2_link" pos="0.03210159698893431 0.0 0.032101596988934306">
                <joint name="back_right_slipping_2_joint" type="hinge" pos="0 0 0" axis="0.01720319397786861 0.0435 -0.017203193977868615" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_right_roller_3_link" pos="0.011750000000000005 0.0 0.0438515969889343">
                <joint name="back_right_slipping_3_joint" type="hinge" pos="0 0 0" axis="0.023500000000000004 0.0435 -0.006296806022131389" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_right_roller_4_link" pos="-0.011749999999999993 0.0 0.04385159698893431">
                <joint name="back_right_slipping_4_joint" type="hinge" pos="0 0 0" axis="0.023499999999999993 0.0435 0.006296806022131382" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_right_roller_5_link" pos="-0.0321015969889343 0.0 0.03210159698893432">
                <joint name="back_right_slipping_5_joint" type="hinge" pos="0 0 0" axis="0.01720319397786862 0.0435 0.0172031939778686" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_right_roller_6_link" pos="-0.0438515969889343 0.0 0.01175000000000001">
                <joint name="back_right_slipping_6_joint" type="hinge" pos="0 0 0" axis="0.006296806022131389 0.0435 0.02350000000000001" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_right_roller_7_link" pos="-0.043851596988934316 0.0 -0.01174999999999999">
                <joint name="back_right_slipping_7_joint" type="hinge" pos="0 0 0" axis="-0.006296806022131375 0.0435 0.023499999999999993" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_right_roller_8_link" pos="-0.03210159698893432 0.0 -0.03210159698893429">
                <joint name="back_right_slipping_8_joint" type="hinge" pos="0 0 0" axis="-0.017203193977868604 0.0435 0.017203193977868618" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_right_roller_9_link" pos="-0.011750000000000016 0.0 -0.0438515969889343">
                <joint name="back_right_slipping_9_joint" type="hinge" pos="0 0 0" axis="-0.023500000000000014 0.0435 0.006296806022131396" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_right_roller_10_link" pos="0.011749999999999981 0.0 -0.043851596988934316">
                <joint name="back_right_slipping_10_joint" type="hinge" pos="0 0 0" axis="-0.023499999999999976 0.0435 -0.006296806022131368" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_right_roller_11_link" pos="0.032101596988934285 0.0 -0.032101596988934326">
                <joint name="back_right_slipping_11_joint" type="hinge" pos="0 0 0" axis="-0.017203193977868635 0.0435 -0.01720319397786861" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>
        </body>

        <body name="back_left_wheel_intermediate_link" pos="-0.2225 0.2045 0">
            <inertial pos="0 0 0" quat="0.707107 0 0 0.707107" mass="6.5" diaginertia="0.0524193 0.0303095 0.0303095" />
            <joint name="back_left_wheel_rolling_joint" pos="0 0 0" axis="0 1 0" />
            <geom size="0.120 0.0435" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.2 0.2 0.2 0.5" contype="1" conaffinity="0" group="3"/>

            <body name="back_left_roller_0_link" pos="0.04385159698893431 0.0 0.011749999999999998">
                <joint name="back_left_slipping_0_joint" type="hinge" pos="0 0 0" axis="-0.006296806022131382 0.0435 0.023499999999999997" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_left_roller_1_link" pos="0.03210159698893431 0.0 0.032101596988934306">
                <joint name="back_left_slipping_1_joint" type="hinge" pos="0 0 0" axis="-0.01720319397786861 0.0435 0.017203193977868615" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_left_roller_2_link" pos="0.011750000000000005 0.0 0.0438515969889343">
                <joint name="back_left_slipping_2_joint" type="hinge" pos="0 0 0" axis="-0.023500000000000004 0.0435 0.006296806022131389" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_left_roller_3_link" pos="-0.011749999999999993 0.0 0.04385159698893431">
                <joint name="back_left_slipping_3_joint" type="hinge" pos="0 0 0" axis="-0.023499999999999993 0.0435 -0.006296806022131382" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_left_roller_4_link" pos="-0.0321015969889343 0.0 0.03210159698893432">
                <joint name="back_left_slipping_4_joint" type="hinge" pos="0 0 0" axis="-0.01720319397786862 0.0435 -0.0172031939778686" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_left_roller_5_link" pos="-0.0438515969889343 0.0 0.011750000000000012">
                <joint name="back_left_slipping_5_joint" type="hinge" pos="0 0 0" axis="-0.006296806022131389 0.0435 -0.02350000000000001" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_left_roller_6_link" pos="-0.043851596988934316 0.0 -0.011749999999999991">
                <joint name="back_left_slipping_6_joint" type="hinge" pos="0 0 0" axis="0.006296806022131375 0.0435 -0.023499999999999993" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_left_roller_7_link" pos="-0.03210159698893432 0.0 -0.03210159698893429">
                <joint name="back_left_slipping_7_joint" type="hinge" pos="0 0 0" axis="0.017203193977868604 0.0435 -0.017203193977868618" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_left_roller_8_link" pos="-0.011750000000000014 0.0 -0.0438515969889343">
                <joint name="back_left_slipping_8_joint" type="hinge" pos="0 0 0" axis="0.023500000000000014 0.0435 -0.006296806022131396" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_left_roller_9_link" pos="0.01174999999999998 0.0 -0.043851596988934316">
                <joint name="back_left_slipping_9_joint" type="hinge" pos="0 0 0" axis="0.023499999999999976 0.0435 0.006296806022131368" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_left_roller_10_link" pos="0.032101596988934285 0.0 -0.032101596988934326">
                <joint name="back_left_slipping_10_joint" type="hinge" pos="0 0 0" axis="0.017203193977868635 0.0435 0.01720319397786861" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>

            <body name="back_left_roller_11_link" pos="0.0438515969889343 0.0 -0.01175000000000001">
                <joint name="back_left_slipping_11_joint" type="hinge" pos="0 0 0" axis="0.006296806022131396 0.0435 0.02350000000000002" damping="0" limited="false" actuatorfrclimited="false"/>
                <inertial pos="0 0 0" quat="0.711549 0.711549 0 0 " mass="0.001" diaginertia="0.00001 0.00001 0.00001" />
                <geom size="0.08" quat="1 0 0 0" type="sphere" rgba="0.2 0.2 0.2 1" contype="1" conaffinity="0" group="3"/>
            </body>
        </body>
    
    </body>

    </body>
    </worldbody>

    <actuator>
        <velocity name="front_right_wheel_rolling_joint" joint="front_right_wheel_rolling_joint" kv="200" forcerange="-10 10"/>
        <velocity name="front_left_wheel_rolling_joint" joint="front_left_wheel_rolling_joint" kv="200" forcerange="-10 10"/>
        <velocity name="back_right_wheel_rolling_joint" joint="back_right_wheel_rolling_joint" kv="200" forcerange="-10 10"/>
        <velocity name="back_left_wheel_rolling_joint" joint="back_left_wheel_rolling_joint" kv="200" forcerange="-10 10"/>
    </actuator>
</mujoco>
