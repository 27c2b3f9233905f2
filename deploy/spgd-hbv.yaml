# spgd on the study's cell: driver kind `hardware` with the study's camera, the HBV OV9732
# binocular UVC module (one USB device, 2560x720 MJPG at 30 FPS, both 1280x720 views side by side,
# the left half camera 1), and a Modbus TCP pressure regulator shared by both SPAs.
# docs/hardware-camera.md: finding the camera, the udev rule that makes /dev/spg-stereo, the
# camera.* keys and calibrating it; docs/hardware.md: the regulator's keys, wiring and vent rules.
# The register map below is an EXAMPLE: take your regulator's own map from its manual.
# Relative paths are resolved against this file's folder. A test (tests/hardware/
# test_deploy_config.cpp) loads this file through the daemon's parser and builds its driver.
listen: 127.0.0.1:50051          # loopback only; port 0 binds a free port
gripper_id: spg-hbv-cell

storage:
  path: /var/lib/spgd/spgd.db
  # CalibrateCamera writes stereo-<operation>.yml here and makes it the active calibration
  calibrations: /var/lib/spgd/calibrations

driver:
  kind: hardware
  pressure_channels: 1
  # The regulator (Modbus TCP). The loopback address stands for the regulator's (or its
  # gateway's) address on the cell's own network.
  regulator_transport: tcp
  regulator_host: 127.0.0.1
  regulator_port: 502
  regulator_unit_id: 1
  regulator_timeout_ms: 200
  regulator_retries: 2
  regulator_setpoint_register: 0         # holding 0, uint16, 0.1 kPa per count
  regulator_setpoint_type: uint16
  regulator_setpoint_scale: 0.1
  regulator_pressure_register: 2         # input 2-3, float32 kPa, high word first
  regulator_pressure_table: input
  regulator_pressure_type: float32
  regulator_word_order: high_first
  regulator_vent_coil: 0
  regulator_vent_setpoint_kpa: 0
  regulator_status_register: 10
  regulator_status_table: input
  regulator_alarm_bits: "0:OVERPRESSURE,1:SUPPLY_LOW"
  regulator_min_kpa: 0
  regulator_max_kpa: 100
  regulator_resolution_kpa: 0.1
  rig: none
  # The HBV OV9732 module: one V4L2 device (named by the udev rule of docs/hardware-camera.md;
  # /dev/video2 or an index also work), side-by-side frames split into two 1280x720 views.
  camera.device: /dev/spg-stereo
  camera.layout: side_by_side
  camera.backend: v4l2
  camera.width: 2560               # both views: 2 x 1280
  camera.height: 720
  camera.fps: 30
  camera.fourcc: MJPG              # the module's 2560x720 mode at 30 FPS is MJPG only
  camera.frame_timeout_ms: 2000
  camera.swap_views: false         # true if the module's right half is the reference camera
  # camera.exposure / camera.gain: in the device's units (v4l2-ctl --list-ctrls); absent: auto.
  # camera.calibration: a stereo calibration file of 1280x720 views (absolute path); not needed
  # once `spgctl calibrate-camera` has stored one (the stored active calibration wins).
  limit_max_kpa: 90

safety:
  min_pressure_kpa: 0
  max_pressure_kpa: 90
  max_sweep_steps: 50
  closed_loop_max_iterations: 10
  max_closed_loop_step_kpa: 10

sensing:
  settle_consecutive_reads: 5
  settle_tolerance_kpa: 0.5
  settle_timeout_ms: 10000
  frames_per_step: 1

telemetry:
  enabled: true
  domain_id: 0
  config: cyclonedds-loopback.xml
  state_rate_hz: 100
  ros2: false

log:
  level: info
