# spgd on a real gripper cell: driver kind `hardware` with a Modbus TCP pressure regulator shared by
# both SPAs (docs/hardware.md: every key, the wiring checklist and the vent rules). The register
# map below is an EXAMPLE: take your regulator's own map (addresses, types, scaling, word order,
# alarm bits) from its manual. Relative paths are resolved against this file's folder.
listen: 127.0.0.1:50051          # loopback only; port 0 binds a free port
gripper_id: spg-cell-1

storage:
  path: /var/lib/spgd/spgd.db

driver:
  kind: hardware
  pressure_channels: 1           # 1: one regulator for both SPAs; 2: left_/right_regulator_*
  # Connection (Modbus TCP). The loopback address stands for the regulator's (or its gateway's)
  # address on the cell's own network. RTU instead: regulator_transport: rtu,
  # regulator_device: /dev/ttyUSB0, regulator_baud: 19200, regulator_parity: E.
  regulator_transport: tcp
  regulator_host: 127.0.0.1
  regulator_port: 502
  regulator_unit_id: 1
  regulator_timeout_ms: 200      # response timeout of one transaction
  regulator_retries: 2           # extra attempts before the device counts as lost
  # Register map (0-based protocol addresses, as the manual's "register 40001" is holding 0).
  regulator_setpoint_register: 0         # holding register(s) of the set-point
  regulator_setpoint_type: uint16        # uint16 | int16 | float32
  regulator_setpoint_scale: 0.1          # kPa per count: kPa = raw * scale + offset
  regulator_setpoint_offset: 0
  regulator_pressure_register: 2         # measured pressure
  regulator_pressure_table: input        # input | holding
  regulator_pressure_type: float32
  regulator_word_order: high_first       # float32 word order: high_first (ABCD) | low_first (CDAB)
  regulator_pressure_scale: 1            # the float is already kPa
  regulator_vent_coil: 0                 # optional: coil written ON to vent (omit: set-point only)
  regulator_vent_setpoint_kpa: 0         # the set-point written to vent
  regulator_status_register: 10          # optional alarm register (uint16)
  regulator_status_table: input
  regulator_alarm_bits: "0:OVERPRESSURE,1:SUPPLY_LOW,3:SENSOR_FAULT"
  regulator_min_kpa: 0                   # the regulator's range (capabilities)
  regulator_max_kpa: 100
  regulator_resolution_kpa: 0.1
  rig: none                      # modbus: the calibration rig's rig_* keys (docs/hardware.md)
  camera: none                   # the stereo camera's keys (docs/hardware.md)
  limit_max_kpa: 90              # hard limit below the device's range (can only narrow)

safety:
  min_pressure_kpa: 0
  max_pressure_kpa: 90
  max_sweep_steps: 50
  closed_loop_max_iterations: 10
  max_closed_loop_step_kpa: 10

sensing:
  settle_consecutive_reads: 5
  settle_tolerance_kpa: 0.5
  settle_timeout_ms: 10000       # steady-clock milliseconds on real hardware
  frames_per_step: 1

telemetry:
  enabled: true
  domain_id: 0
  config: cyclonedds-loopback.xml
  state_rate_hz: 100
  ros2: false

log:
  level: info
