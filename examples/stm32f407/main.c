/* Integration sketch for the generated controller nv_flc on an STM32F407: TIM6 interrupts once a
 * control period; the handler reads both wheel encoders (TIM3, TIM4 in encoder mode) and the
 * IMU heading, forms the heading error to the target bearing, runs nv_flc_step() and hands the
 * wheel set-points to the motor driver.
 *
 * Integer arithmetic only at run time. Every physical constant is converted into its Q format
 * once, at compile time, with the header's macros (NV_FLC_HEADING_ERROR_Q, NV_FLC_VELOCITY_Q,
 * NV_FLC_WHEEL_FRACTION_BITS); the handler adds, shifts and compares codes. An interrupt
 * handler without floating-point instructions also never makes the core save the FPU
 * registers (lazy stacking, the Cortex-M4F default; PM0214 "Floating-point context control
 * register"). */
#include <stdint.h>

#include "board.h"
#include "control.h"
#include "nv_flc.h"
#include "stm32f407_regs.h"

#ifndef FLC_CONTROL_PERIOD_US
#error "define FLC_CONTROL_PERIOD_US, the spec's control_period_s in microseconds (CMakeLists.txt reads it from the spec)"
#endif
/* TIM6 counts microseconds and ARR is 16 bits: the control period must be 1 to 65536 us. */
#if (FLC_CONTROL_PERIOD_US < 1) || (FLC_CONTROL_PERIOD_US > 65536)
#error "FLC_CONTROL_PERIOD_US must be 1 to 65536 (TIM6 counts microseconds in a 16-bit ARR)"
#endif

/* TIM6's kernel clock. After reset the core runs from the 16 MHz HSI with APB1 undivided, so
 * TIM6 counts at 16 MHz; with CubeMX's 168 MHz set-up (APB1 = HCLK / 4) it is 2 x 42 = 84 MHz
 * (RM0090 7.2 "Clocks": timers run at twice PCLK1 when APB1 is divided). */
#ifndef TIM6_CLOCK_HZ
#define TIM6_CLOCK_HZ 16000000u
#endif
#if (TIM6_CLOCK_HZ % 1000000u) != 0u
#error "TIM6_CLOCK_HZ must be a whole number of MHz (the prescaler makes 1 MHz ticks)"
#endif
#define CONTROL_IRQ_PRIORITY 1u /* 0 (most urgent) to 15 */

/* The robot's encoders: 1024 lines, counted on both edges of both channels (x4). */
#define ENCODER_COUNTS_PER_REV 4096.0
/* The motors are mirror images, so one encoder counts down while the robot drives forward. */
#define LEFT_ENCODER_SIGN 1
#define RIGHT_ENCODER_SIGN (-1)

#define PI_RAD 3.14159265358979323846
#define CRUISE_VELOCITY_MPS 0.6
#define TARGET_BEARING_RAD 0.78539816339744831 /* 45 degrees left of the map's x axis */

/* One encoder count in one period as a wheel speed: 2 pi / (counts per rev * period) rad/s, in
 * Q5.10 rad/s (NV_FLC_WHEEL_FRACTION_BITS) with 8 more fraction bits, so the rounding error
 * stays below 1/256 LSB a count. */
#define COUNT_GAIN_SHIFT 8u
#define COUNT_GAIN_SCALE 262144.0 /* 2^(10 + COUNT_GAIN_SHIFT) */
#if (NV_FLC_WHEEL_FRACTION_BITS + COUNT_GAIN_SHIFT) != 18u
#error "COUNT_GAIN_SCALE is 2^18: change it with the wheel format (NV_FLC_WHEEL_FRACTION_BITS)"
#endif

/* Written by the guidance code in thread mode, read by the interrupt; a 16-bit aligned access
 * is atomic on the Cortex-M4. Q2.13 rad, counterclockwise from the map's x axis. */
static volatile int16_t target_bearing_q = NV_FLC_HEADING_ERROR_Q(TARGET_BEARING_RAD);

/* Encoder counts at the previous control step; only the interrupt touches them. */
static uint16_t left_count_last;
static uint16_t right_count_last;

static int32_t clamp_i32(int32_t x, int32_t lo, int32_t hi)
{
  return (x < lo) ? lo : ((x > hi) ? hi : x);
}

/* wrap(heading - bearing) into (-pi, pi], the spec's heading_error convention
 * (robot_minus_target). Both angles are Q2.13 rad in [-pi, pi]; their difference spans
 * [-2 pi, 2 pi], beyond Q2.13's +-4 rad, so it is formed in 32 bits and wrapped once. */
static int16_t heading_error_q(int16_t heading_q, int16_t bearing_q)
{
  static const int16_t pi_q = NV_FLC_HEADING_ERROR_Q(PI_RAD); /* Q2.13 rad */
  int32_t error = (int32_t)heading_q - bearing_q;
  if (error > pi_q) {
    error -= 2 * (int32_t)pi_q;
  } else if (error <= -pi_q) {
    error += 2 * (int32_t)pi_q;
  } else {
    /* already in (-pi, pi] */
  }
  return (int16_t)error;
}

/* A wheel's speed over the last period, Q5.10 rad/s, forward positive. The 16-bit counter
 * wraps; the difference of two readings taken modulo 2^16 is right as long as the wheel turns
 * less than half the counter range (8 revolutions) a period. */
static int16_t wheel_speed_q(uint32_t timer_base, uint16_t *last_count, int32_t sign)
{
  static const int32_t wheel_speed_per_count_q =
      (int32_t)(((2.0 * PI_RAD * COUNT_GAIN_SCALE * 1e6) / (ENCODER_COUNTS_PER_REV * (double)FLC_CONTROL_PERIOD_US)) + 0.5);
  const uint16_t count = (uint16_t)TIM_CNT(timer_base);
  const uint16_t delta_bits = (uint16_t)(count - *last_count);
  /* The 16-bit difference as a signed count, without the implementation-defined conversion
   * of a value above INT16_MAX: (bits ^ 2^15) - 2^15. */
  const uint32_t delta_offset = (uint32_t)delta_bits ^ 0x8000u;
  const int32_t delta = (int32_t)delta_offset - 32768;
  *last_count = count;
  const int32_t scaled = sign * delta * wheel_speed_per_count_q; /* < 2^15 * 2^16: fits */
  /* Rounded half up; the shift is of a pattern offset by 2^31, which unsigned arithmetic
   * keeps non-negative (C99 leaves the right shift of a negative value to the implementation). */
  const uint32_t biased = ((uint32_t)scaled + 0x80000000u) + ((uint32_t)1u << (COUNT_GAIN_SHIFT - 1u));
  const uint32_t shifted = biased >> COUNT_GAIN_SHIFT;
  const uint32_t offset = 0x80000000u >> COUNT_GAIN_SHIFT;
  const int32_t speed = (int32_t)shifted - (int32_t)offset;
  return (int16_t)clamp_i32(speed, INT16_MIN, INT16_MAX);
}

/* The control step. Its name puts it at TIM6's slot of the vector table (startup file). */
void TIM6_DAC_IRQHandler(void)
{
  /* UIF is TIM6's only flag and clears on writing 0. Clearing it first leaves the write time
   * to reach the timer before the handler returns, so the interrupt cannot fire twice. */
  TIM_SR(TIM6_BASE) = 0u;

  const int16_t left_measured_q = wheel_speed_q(TIM4_BASE, &left_count_last, LEFT_ENCODER_SIGN);
  const int16_t right_measured_q = wheel_speed_q(TIM3_BASE, &right_count_last, RIGHT_ENCODER_SIGN);
  const int16_t error_q = heading_error_q(imu_heading_q(), target_bearing_q);

  /* nv_flc_step's velocity is both an input of the rule base and the v of the kinematics
   * wheel = (v +- omega * b / 2) / R. The sketch passes the commanded cruise speed, as the
   * simulator's ideal plant does: an encoder estimate would keep a robot at rest at rest. */
  static const int16_t cruise_velocity_q = NV_FLC_VELOCITY_Q(CRUISE_VELOCITY_MPS); /* Q1.14 m/s */
  nv_flc_output_t out;
  nv_flc_step(error_q, cruise_velocity_q, &out);
  motor_set_wheel_speeds(out.wheel_left_q, out.wheel_right_q, left_measured_q, right_measured_q);
}

/* The target the controller steers to, Q2.13 rad in [-pi, pi]; call from thread mode. */
void flc_set_target_bearing(int16_t bearing_q)
{
  target_bearing_q = bearing_q;
}

/* TIM4 on PB6/PB7 (left wheel) and TIM3 on PA6/PA7 (right wheel), both alternate function 2
 * (STM32F407 datasheet DS8626, Table 9 "Alternate function mapping"). */
static void encoder_pins_init(uint32_t gpio_base)
{
  GPIO_MODER(gpio_base) = (GPIO_MODER(gpio_base) & ~(GPIO_FIELD2(6u, 0x3u) | GPIO_FIELD2(7u, 0x3u))) |
                          GPIO_FIELD2(6u, GPIO_MODE_ALTERNATE) | GPIO_FIELD2(7u, GPIO_MODE_ALTERNATE);
  GPIO_PUPDR(gpio_base) = (GPIO_PUPDR(gpio_base) & ~(GPIO_FIELD2(6u, 0x3u) | GPIO_FIELD2(7u, 0x3u))) |
                          GPIO_FIELD2(6u, GPIO_PULL_UP) | GPIO_FIELD2(7u, GPIO_PULL_UP);
  GPIO_AFRL(gpio_base) = (GPIO_AFRL(gpio_base) & ~(GPIO_FIELD4(6u, 0xFu) | GPIO_FIELD4(7u, 0xFu))) |
                         GPIO_FIELD4(6u, GPIO_AF2) | GPIO_FIELD4(7u, GPIO_AF2);
}

/* Encoder interface mode: RM0090 18.3.12 "Encoder interface mode". */
static void encoder_timer_init(uint32_t timer_base)
{
  TIM_CR1(timer_base) = 0u;
  TIM_CCMR1(timer_base) = TIM_CCMR1_CC1S_TI1 | TIM_CCMR1_IC1F_N8 | TIM_CCMR1_CC2S_TI2 | TIM_CCMR1_IC2F_N8;
  TIM_CCER(timer_base) = 0u; /* both inputs non-inverted, captures disabled */
  TIM_SMCR(timer_base) = TIM_SMCR_SMS_ENCODER3;
  TIM_ARR(timer_base) = 0xFFFFu;
  TIM_CNT(timer_base) = 0u;
  TIM_CR1(timer_base) = TIM_CR1_CEN;
}

static void encoders_init(void)
{
  RCC_AHB1ENR |= RCC_AHB1ENR_GPIOAEN | RCC_AHB1ENR_GPIOBEN;
  RCC_APB1ENR |= RCC_APB1ENR_TIM3EN | RCC_APB1ENR_TIM4EN;
  /* Reading back gives the clocks the two cycles the STM32F40x errata (ES0182, "Delay after an
   * RCC peripheral clock enabling") asks for before the first access. */
  (void)RCC_APB1ENR;
  encoder_pins_init(GPIOA_BASE);
  encoder_pins_init(GPIOB_BASE);
  encoder_timer_init(TIM3_BASE);
  encoder_timer_init(TIM4_BASE);
  right_count_last = (uint16_t)TIM_CNT(TIM3_BASE);
  left_count_last = (uint16_t)TIM_CNT(TIM4_BASE);
}

/* TIM6 (RM0090 20 "Basic timers"): 1 MHz ticks, an update interrupt every control period. */
static void control_timer_init(void)
{
  RCC_APB1ENR |= RCC_APB1ENR_TIM6EN;
  (void)RCC_APB1ENR;
  TIM_PSC(TIM6_BASE) = (TIM6_CLOCK_HZ / 1000000u) - 1u;
  TIM_ARR(TIM6_BASE) = (uint32_t)FLC_CONTROL_PERIOD_US - 1u;
  TIM_CR1(TIM6_BASE) = TIM_CR1_URS | TIM_CR1_ARPE;
  TIM_EGR(TIM6_BASE) = TIM_EGR_UG; /* loads PSC now; URS keeps it from raising an interrupt */
  TIM_SR(TIM6_BASE) = 0u;
  TIM_DIER(TIM6_BASE) = TIM_DIER_UIE;
  NVIC_IPR(TIM6_DAC_IRQN) = (uint8_t)(CONTROL_IRQ_PRIORITY << 4u);
  NVIC_ISER(TIM6_DAC_IRQN / 32u) = (uint32_t)1u << (TIM6_DAC_IRQN % 32u);
  TIM_CR1(TIM6_BASE) |= TIM_CR1_CEN;
}

int main(void)
{
  encoders_init();
  control_timer_init();
  for (;;) {
    __asm__ volatile("wfi"); /* everything happens in the interrupt */
  }
}
