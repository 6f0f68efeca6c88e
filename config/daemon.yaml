# dexhand-daemon configuration: every key with its default (= ControllerConfig's).
# A missing key keeps its default; an unknown key or a value out of range is refused at
# start with the file, line, key and allowed range. Units: SI (s, Hz, N, m, rad).
daemon:
  lcm_url: "udpm://239.255.76.67:7667?ttl=0"  # must carry ttl=0 (or memq://)
  rate_hz: 1000.0               # loop rate [100, 5000]; the controller's dt = 1 / rate
  realtime_priority: 80         # SCHED_FIFO priority of the loop [0, 99]; 0 = do not ask
  state_wait_fraction: 0.85     # part of a period a tick waits for its HAND_STATE [0, 0.9]
  receive_buffer_bytes: 4194304 # udpm kernel receive buffer (LCM's default 212 kB loses bursts)
  queue_capacity: 1000          # LCM subscription queue (LCM's default: 30)
  hold_after_close: true        # CLOSE -> HOLD when the grasp reflex reports closing done
  status_rate_hz: 100.0         # GRASP_STATUS
  stats_rate_hz: 10.0           # CONTROLLER_STATS
  watchdog:
    timeout: 0.02               # s without a fresh HAND_STATE -> SAFE [0.002, 1]
    resume_within: 0.2          # s: shorter gaps resume the task, longer ones go IDLE
  channels:
    hand_state: HAND_STATE
    object_state: OBJECT_STATE
    task_command: TASK_COMMAND
    hand_command: HAND_COMMAND
    grasp_status: GRASP_STATUS
    slip_event: SLIP_EVENT
    controller_stats: CONTROLLER_STATS

controller:
  object: block                 # bundled name (block, cassette, card, soda_can, sphere, pen) or URDF path
  gravity: [0.0, 0.0, -9.81]    # m/s^2 in the palm frame: palm up; e.g. [0, 9.81, 0] with the palm turned
  # Tendons and command limits
  pretension: 2.0               # N in every tendon: the safe command
  max_tension_rate: 4000.0      # N/s per tendon
  # The grasp
  grasp_fingers: 7              # bit mask: thumb 1, index 2, middle 4, ring 8
  mu: 0.3                       # friction coefficient of the planned cones (< slip.threshold)
  cone_sides: 8
  f_min: 0.3                    # N per contact
  f_max: 12.0                   # N per contact
  grip: 2.0                     # N: nominal grip
  # Computed torque (seed 003)
  kp_position: 100.0            # 1/s^2
  kv_position: 20.0             # 1/s
  kp_rotation: 100.0            # 1/s^2
  kv_rotation: 20.0             # 1/s
  ks_internal: 20.0             # 1/s (ks_internal * dt < 1)
  max_internal_correction: 4.0  # N
  max_object_acceleration: 20.0  # m/s^2 and rad/s^2
  ki_position: 0.0              # 1/s^3: pose integral, off (< kv * kp)
  ki_rotation: 0.0              # 1/s^3
  qp_time_limit_us: 200.0       # us per force-distribution solve
  tendon_rows: 1                # the distribution keeps the tendons within their limits
  tendon_margin: 1.0            # N kept free below T_max
  # Stiffness of the grasp (seed 004 F = K dx) and of the object's orientation
  grasp_stiffness: 300.0        # N/m per finger
  grasp_damping: 2.0            # N s/m per finger
  object_rotation_stiffness: 0.3  # N m/rad
  object_rotation_damping: 0.01   # N m s/rad
  # Redundancy
  posture_kp: 0.05              # N m/rad
  posture_kd: 0.001             # N m s/rad
  damping_lambda: 0.005         # m/rad
  # Free fingers and CLOSE (grasp reflex, seed 004 sec. 6.1)
  finger_kd: 0.001              # N m s/rad
  close_speed: 0.2              # m/s
  close_stiffness: 300.0        # N/m
  close_damping: 1.0            # N s/m
  close_max_force: 3.0          # N
  close_threshold: 1.0          # N: thumb normal force that ends closing
  close_debounce_ticks: 5
  # Hybrid force/position (seed 004 eq. 1)
  hybrid_stiffness: 300.0       # N/m
  hybrid_damping: 3.0           # N s/m
  hybrid_force_gain: 0.5        # [0, 2)
  # Input checks
  stale_after: 0.02             # s
  joint_margin: 0.3             # rad beyond the joint limits
  max_joint_velocity: 60.0      # rad/s
  max_tension_reading: 200.0    # N
  max_object_distance: 0.5      # m
  joint_limit_stiffness: 0.5    # N m/rad
  slip:                         # slip reflex (seed 004 sec. 6.1)
    threshold: 0.35             # |f_t| / f_n
    hysteresis: 0.2
    debounce_ticks: 5
    raise_rate: 20.0            # N/s
    decay_rate: 2.0             # N/s
    max_grip: 10.0              # N
    min_normal_force: 0.2       # N
  contact:
    force_on: 0.3               # N
    force_off: 0.1              # N
    max_gap: 0.01               # m
  estimator:
    singular_threshold: 0.01
    max_damping: 0.01
    filter_hz: 50.0             # Hz; 0 disables the low-pass
