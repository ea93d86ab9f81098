# Target for the operator's active side stick (paper Sec. IV-C, Table IV): the stick is driven towards the
# normalised automatic input with the given stiffness.
std_msgs/Header header
float64 pitch             # target pitch = u_m in [-1, 1] (eq. 34)
float64 roll              # target roll = r_m in [-1, 1] (eq. 35)
float64 pitch_stiffness   # k_fx, device units (Table IV: 1000)
float64 roll_stiffness    # k_fpsi, device units (Table IV: 1000)
bool enabled              # false: release the stick (no force)
