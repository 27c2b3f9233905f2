# spgd's gripper state with the control lease (topic /spg/gripper_state_v2, beside
# /spg/gripper_state; best effort: subscribe with the sensor-data QoS). GripperState's fields in
# the same order, the lease appended. Wire twin: proto/dds/ros2.idl spg_msgs::msg::dds_::GripperState2_.
uint8 STATE_IDLE=0
uint8 STATE_SENSING=1
uint8 STATE_GRASPING=2
uint8 STATE_HOLDING=3
uint8 STATE_VENTING=4
uint8 STATE_FAULT=5

builtin_interfaces/Time stamp     # when the state was sampled, in clock `clock`
string<=64 gripper_id             # several grippers share the topic: tell them apart by this
string<=32 clock                  # "realtime" (system clock) or "monotonic" (same host only)
uint64 sequence_number            # +1 per sample of this gripper; a jump is a lost sample
uint8 state                       # STATE_*
string<=64 operation_id           # empty when no operation runs
float64 commanded_pressure_kpa
float64 measured_pressure_kpa
float64 left_deflection_mm
bool left_deflection_valid
float64 right_deflection_mm
bool right_deflection_valid
float64 estimated_force_n         # NaN if unknown
int32 fault_code                  # 0: no fault
string<=256 fault_text
bool lease_enabled                # leases are configured; false: no lease, the rest is empty
bool lease_held                   # a live lease exists: only its holder commands motions
string<=256 lease_holder          # the identity holding the live lease; empty when none
builtin_interfaces/Time lease_expire_time  # system clock; expires then unless retained; 0: none
bool lease_expired                # the last lease was not retained in time: no motion until
                                  # a client acquires it (holder empty)
