# The chassis' exact state and reference at one controller sample (sph_msgs).
# Positions in m in the slope frame, angles in rad.
std_msgs/Header header
# Simulated time of the sample, s.
float64 t_s
float64 x_m
float64 y_m
float64 yaw_rad
# Body-frame velocities.
float64 vx_m_s
float64 vy_m_s
float64 yaw_rate_rad_s
float64 ref_x_m
float64 ref_y_m
float64 ref_yaw_rad
# Distance from the reference position, mm.
float64 error_mm
