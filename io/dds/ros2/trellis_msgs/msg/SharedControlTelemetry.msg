# Shared-controller telemetry, one message per control tick (or decimated). Symbols as in the paper.

# watchdog_flags bits
uint32 POSE_STALE=1
uint32 JOY_STALE=2
uint32 OBSTACLES_STALE=4
uint32 INPUT_REJECTED=8
uint32 STOPPED=16
uint32 HUMAN_RELEASED=32
uint32 OVERRUN=64
uint32 SHUTDOWN=128
# mode values
uint8 MODE_AUTOMATIC=0
uint8 MODE_SHARED=1
uint8 MODE_MANUAL=2
uint8 MODE_STOPPED=3

std_msgs/Header header
uint64 tick
uint8 mode
# tracking (eqs. 7, 15-20)
float64 error_x_b
float64 error_y_b
float64 error_psi_b
float64 lambda
float64 lyapunov_v
# reference time scaling (eqs. 42-43)
float64 h
float64 epsilon
# shared control (eqs. 36-41): e^{-V_hx}, e^{-V_hpsi}
float64 intent_weight_x
float64 intent_weight_psi
# CBF avoidance (eqs. 26-32)
bool cbf_active
float64 cbf_b
float64 cbf_i
float64 cbf_j
# commands
float64 u_auto
float64 r_auto
float64 u_cmd
float64 r_cmd
# executor and watchdogs
uint32 watchdog_flags
uint64 overrun_count
uint64 rejected_count
float64 tick_compute_time
