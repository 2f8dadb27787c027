# The Unitree Aliengo as Surefoot's controller and HAL see it. Loaded and validated by
# LoadRobotConfig (config/config_loader.h): every key below is required, unknown keys are refused,
# and each value must lie in the range given in its comment. SI units; angles in rad.
# Sources, by section: ALIENGO = docs/aliengo-parameters.md (Unitree's URDF and SDK figures, each
# with its source); CAN = docs/can-motor-protocol.md (the MIT Mini Cheetah protocol).

# Robot model for the controller and the simulator. String; a relative path starts at this file's
# folder; the file must exist. The project's own URDF, written from ALIENGO.
urdf: aliengo.urdf

# Value ranges of the MIT motor protocol's fixed-point fields, per motor model (CAN §1.4). A
# command is saturated to these before packing and replies are decoded over them, so the emulator
# and the motors must use the same figures. The Aliengo's motors do not speak this protocol
# (CAN §3: Unitree uses its own UDP/RS-485 link), so these ranges are the project's choice:
# the MIT defaults for p, kp, kd (CAN §1.4) and v/t ranges that cover the Aliengo's limits
# (ALIENGO §5) with about 13 % margin, so a command at a limit is never clipped.
# Keys of each entry (each *_max must be above its *_min):
#   name        string, unique; joints refer to a model by its index in this list (0-based)
#   p_min/p_max position field range, rad, each in [-1000, 1000]
#   v_min/v_max velocity field range, rad/s, each in [-1000, 1000]; must cover +-velocity_limit
#   kp_min/kp_max  stiffness field range, N m/rad, each in [0, 10000]
#   kd_min/kd_max  damping field range, N m s/rad, each in [0, 1000]
#   t_min/t_max torque field range, N m, each in [-1000, 1000]; must cover +-torque_limit
#   gear_ratio  frame value = joint value * gear_ratio (position, velocity; torque divided by it),
#               in (0, 1000]; 1: the motors report joint-side values (Aliengo: ratio unknown,
#               ALIENGO §6, so the joint side is what crosses the bus)
# 1 to 12 entries.
motor_models:
  - name: aliengo_hip_thigh  # hip and thigh: 35.278 N m, 20 rad/s (ALIENGO §5)
    p_min: -12.5
    p_max: 12.5
    v_min: -30.0
    v_max: 30.0
    kp_min: 0.0
    kp_max: 500.0
    kd_min: 0.0
    kd_max: 5.0
    t_min: -40.0
    t_max: 40.0
    gear_ratio: 1.0
  - name: aliengo_calf       # calf: 44.4 N m, 15.89 rad/s (ALIENGO §5)
    p_min: -12.5
    p_max: 12.5
    v_min: -30.0
    v_max: 30.0
    kp_min: 0.0
    kp_max: 500.0
    kd_min: 0.0
    kd_max: 5.0
    t_min: -50.0
    t_max: 50.0
    gear_ratio: 1.0

# CAN buses, 1 to 8; joints and the IMU refer to a bus by its index in this list (0-based). One
# bus per leg with three motors, as on the Mini Cheetah (CAN §2): 4 x 3 motors at 1 Mbit/s
# load each bus about 20 % at 250 Hz (CAN §5).
# Keys of each entry:
#   interface  SocketCAN interface name, string of at most 15 characters, unique
#   bitrate    bit/s, integer in [10000, 1000000]; the MIT motors run at 1000000 (CAN §1.1)
#   host_id    CAN id the motors send their replies to (CAN_MASTER), integer in [0, 0x7FF];
#              0 on the Mini Cheetah (CAN §1.1)
buses:
  - {interface: can0, bitrate: 1000000, host_id: 0}  # FR leg
  - {interface: can1, bitrate: 1000000, host_id: 0}  # FL leg
  - {interface: can2, bitrate: 1000000, host_id: 0}  # RR leg
  - {interface: can3, bitrate: 1000000, host_id: 0}  # RL leg

# The 12 joints, exactly in Surefoot order: legs FR, FL, RR, RL, each hip, thigh, calf.
# Keys of each entry:
#   name            URDF joint name; must be the one of its position (FR_hip_joint, ...)
#   lower, upper    position limits the controller enforces, rad, each in [-2 pi, 2 pi],
#                   lower < upper; both must be encodable in the motor model's p range
#   velocity_limit  rad/s, in (0, 1000], within the motor model's v range
#   torque_limit    N m, in (0, 1000], within the motor model's t range
#   bus             index into buses, integer
#   motor_id        the motor's CAN id on its bus, integer in [1, 0x7FF]; unique on the bus and
#                   not the bus's host_id. Hip 1, thigh 2, calf 3 as on the Mini Cheetah (CAN §1.1)
#   direction       +1 or -1: joint angle = direction * motor angle + zero_offset (and velocity,
#                   torque likewise signed)
#   zero_offset     rad, in [-2 pi, 2 pi]; the joint angle at the motor's zero (0: the motor's zero
#                   is the URDF zero pose, legs straight down; set after calibration)
#   motor_model     index into motor_models, integer
# Limits: the tighter of the URDF and the SDK (ALIENGO §5), because the controller must stay
# inside what both the model (simulator) and the real robot's firmware allow:
#   hip   -0.873 .. 0.873. The SDK gives hip -0.873 .. 1.047 (-50 .. 60 deg) once for all four
#         legs, but the hip axis is +x on every leg, so +0.873 is outward on a left leg and inward
#         on a right one; the source does not say whether the SDK mirrors its range per side.
#         +-0.873 lies inside the SDK range on either reading and inside the URDF's +-1.2217.
#   thigh -0.524 .. 3.927 (SDK; the URDF thigh joint is continuous).
#   calf  -2.775 .. -0.646 (SDK lower; URDF upper -0.6458 rounded inward, tighter than the SDK's
#         -0.611).
# Velocity and torque limits: URDF 20 / 20 / 15.89 rad/s, 35.278 / 35.278 / 44.4 N m (ALIENGO §5;
# the same torques in legged_control's task.info).
# Directions: hips +1 (same axis on every leg); thigh and calf -1 on the right legs (FR, RR),
# whose motors face the other way in a mirrored leg, as the Mini Cheetah's side signs do
# (Cheetah-Software rt_spi.cpp). This is the project's bus layout for the emulator and a future
# CAN conversion; it makes a sign error in the HAL show up in the tests.
joints:
  - {name: FR_hip_joint,   lower: -0.873, upper: 0.873,  velocity_limit: 20.0,  torque_limit: 35.278, bus: 0, motor_id: 1, direction: 1,  zero_offset: 0.0, motor_model: 0}
  - {name: FR_thigh_joint, lower: -0.524, upper: 3.927,  velocity_limit: 20.0,  torque_limit: 35.278, bus: 0, motor_id: 2, direction: -1, zero_offset: 0.0, motor_model: 0}
  - {name: FR_calf_joint,  lower: -2.775, upper: -0.646, velocity_limit: 15.89, torque_limit: 44.4,   bus: 0, motor_id: 3, direction: -1, zero_offset: 0.0, motor_model: 1}
  - {name: FL_hip_joint,   lower: -0.873, upper: 0.873,  velocity_limit: 20.0,  torque_limit: 35.278, bus: 1, motor_id: 1, direction: 1,  zero_offset: 0.0, motor_model: 0}
  - {name: FL_thigh_joint, lower: -0.524, upper: 3.927,  velocity_limit: 20.0,  torque_limit: 35.278, bus: 1, motor_id: 2, direction: 1,  zero_offset: 0.0, motor_model: 0}
  - {name: FL_calf_joint,  lower: -2.775, upper: -0.646, velocity_limit: 15.89, torque_limit: 44.4,   bus: 1, motor_id: 3, direction: 1,  zero_offset: 0.0, motor_model: 1}
  - {name: RR_hip_joint,   lower: -0.873, upper: 0.873,  velocity_limit: 20.0,  torque_limit: 35.278, bus: 2, motor_id: 1, direction: 1,  zero_offset: 0.0, motor_model: 0}
  - {name: RR_thigh_joint, lower: -0.524, upper: 3.927,  velocity_limit: 20.0,  torque_limit: 35.278, bus: 2, motor_id: 2, direction: -1, zero_offset: 0.0, motor_model: 0}
  - {name: RR_calf_joint,  lower: -2.775, upper: -0.646, velocity_limit: 15.89, torque_limit: 44.4,   bus: 2, motor_id: 3, direction: -1, zero_offset: 0.0, motor_model: 1}
  - {name: RL_hip_joint,   lower: -0.873, upper: 0.873,  velocity_limit: 20.0,  torque_limit: 35.278, bus: 3, motor_id: 1, direction: 1,  zero_offset: 0.0, motor_model: 0}
  - {name: RL_thigh_joint, lower: -0.524, upper: 3.927,  velocity_limit: 20.0,  torque_limit: 35.278, bus: 3, motor_id: 2, direction: 1,  zero_offset: 0.0, motor_model: 0}
  - {name: RL_calf_joint,  lower: -2.775, upper: -0.646, velocity_limit: 15.89, torque_limit: 44.4,   bus: 3, motor_id: 3, direction: 1,  zero_offset: 0.0, motor_model: 1}

# The IMU's frames on the CAN bus (frame layout: hal/can).
imu:
  bus: 0          # index into buses, integer
  base_id: 0x100  # first of the IMU's CAN ids, integer in [0, 0x7FF]; not the bus's host_id and
                  # no motor id on that bus. Project choice, clear of the motor ids 1..3.

# Standing pose per leg [hip, thigh, calf], rad, legs FR, FL, RR, RL; 4 lists of 3, each angle
# inside its joint's limits. (0, 0.67, -1.3) is unitree_ros's stand() pose: foot 0.398 m below
# the trunk, trunk 0.424 m above flat ground (ALIENGO §7).
nominal_stance:
  - [0.0, 0.67, -1.3]
  - [0.0, 0.67, -1.3]
  - [0.0, 0.67, -1.3]
  - [0.0, 0.67, -1.3]

# A motor reply missing this long after its command counts as missed. ms, integer in [1, 1000],
# and below one WBC period (4 ms at 250 Hz; CheckConfigsCompatible). Three command/reply pairs
# take at most 0.81 ms on a 1 Mbit/s bus (CAN §5) and the motor answers at once (CAN §1.5).
reply_timeout_ms: 2

# Successive missed replies on one joint that raise a fault. Integer in [1, 1000]. 5 x 4 ms =
# 20 ms, shorter than the motor firmware's own 25 ms command timeout (CAN §1.5), so the host
# reacts before the motors go limp.
max_missed_replies: 5
