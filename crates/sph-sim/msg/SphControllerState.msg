# One wheel's controller signals at one controller sample (sph_msgs).
# Angles in rad, voltages in V, speeds in rad/s.
std_msgs/Header header
# Simulated time of the sample, s.
float64 t_s
float64 reference_rad
# Encoder counts.
int64 counts
float64 measured_rad
float64 prediction_rad
float64 model_error_rad
# Output of the filter H, V.
float64 h_v
float64 command_v
float64 compensated_v
float64 applied_v
float64 linear_v
# Disturbance estimate d-hat, V.
float64 disturbance_estimate_v
# True (simulated) shaft angle and speed.
float64 angle_rad
float64 speed_rad_s
float64 terminal_v
# 1 while the wheel is stuck (static friction holds it), else 0.
uint8 stuck
# Active fault: 0 none, 5 stall (the C API's SPH_FAULT_* codes).
uint8 fault
