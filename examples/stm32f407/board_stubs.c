/* Placeholders for the board functions of board.h, so the sketch links and runs on a bare
 * board. They are weak: a definition of the same function anywhere else replaces them. */
#include "board.h"

/* The last call of the stub motor_set_wheel_speeds(), Q5.10 rad/s, to watch in a debugger. */
typedef struct {
  int16_t left_setpoint_q;
  int16_t right_setpoint_q;
  int16_t left_measured_q;
  int16_t right_measured_q;
} board_stub_motor_t;
extern volatile board_stub_motor_t board_stub_motor;
volatile board_stub_motor_t board_stub_motor;

__attribute__((weak)) int16_t imu_heading_q(void)
{
  return 0; /* facing along the x axis */
}

__attribute__((weak)) void motor_set_wheel_speeds(int16_t left_setpoint_q, int16_t right_setpoint_q,
                                                  int16_t left_measured_q, int16_t right_measured_q)
{
  board_stub_motor.left_setpoint_q = left_setpoint_q;
  board_stub_motor.right_setpoint_q = right_setpoint_q;
  board_stub_motor.left_measured_q = left_measured_q;
  board_stub_motor.right_measured_q = right_measured_q;
}
