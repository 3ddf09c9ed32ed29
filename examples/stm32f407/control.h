/**
 * @file control.h
 * @brief What main.c offers the rest of the firmware: the control interrupt, which the vector
 *        table of startup_stm32f407xx.c calls, and the target the controller steers to.
 */
#ifndef CONTROL_H
#define CONTROL_H

#include <stdint.h>

/** TIM6's update interrupt: one control step (encoders, heading error, nv_flc_step, motors). */
void TIM6_DAC_IRQHandler(void);

/**
 * @brief Sets the bearing the robot steers to; call from thread mode (guidance code).
 * @param[in] bearing_q Q2.13 rad in [-pi, pi], counterclockwise from the map's x axis
 */
void flc_set_target_bearing(int16_t bearing_q);

#endif /* CONTROL_H */
