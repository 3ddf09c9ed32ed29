/**
 * @file stm32f407_regs.h
 * @brief The few STM32F407 and Cortex-M4 registers this sketch touches. Base addresses and
 *        offsets are those of the reference manual RM0090 and the Cortex-M4 programming manual
 *        PM0214, cited by section name (and number, which can move between revisions). In a
 *        CubeMX project use the CMSIS device header instead.
 */
#ifndef STM32F407_REGS_H
#define STM32F407_REGS_H

#include <stdint.h>

#define STM32_REG(address) (*(volatile uint32_t *)(address))
#define STM32_REG8(address) (*(volatile uint8_t *)(address))

/* Peripheral base addresses: RM0090 2.3 "Memory map", Table 1 (register boundary addresses). */
#define TIM3_BASE 0x40000400u  /* APB1 */
#define TIM4_BASE 0x40000800u  /* APB1 */
#define TIM6_BASE 0x40001000u  /* APB1 */
#define GPIOA_BASE 0x40020000u /* AHB1 */
#define GPIOB_BASE 0x40020400u /* AHB1 */
#define RCC_BASE 0x40023800u   /* AHB1 */

/* RCC of the STM32F405/407: RM0090 7.3 "RCC registers" (7.3.24 "RCC register map"). */
#define RCC_AHB1ENR STM32_REG(RCC_BASE + 0x30u) /* 7.3.10 */
#define RCC_APB1ENR STM32_REG(RCC_BASE + 0x40u) /* 7.3.13 */
#define RCC_AHB1ENR_GPIOAEN ((uint32_t)1u << 0u)
#define RCC_AHB1ENR_GPIOBEN ((uint32_t)1u << 1u)
#define RCC_APB1ENR_TIM3EN ((uint32_t)1u << 1u)
#define RCC_APB1ENR_TIM4EN ((uint32_t)1u << 2u)
#define RCC_APB1ENR_TIM6EN ((uint32_t)1u << 4u)

/* GPIO: RM0090 8.4 "GPIO registers" (8.4.11 "GPIO register map"). */
#define GPIO_MODER(base) STM32_REG((base) + 0x00u) /* 2 bits a pin; 0b10: alternate function */
#define GPIO_PUPDR(base) STM32_REG((base) + 0x0Cu) /* 2 bits a pin; 0b01: pull-up */
#define GPIO_AFRL(base) STM32_REG((base) + 0x20u)  /* 4 bits a pin, pins 0 to 7 */
#define GPIO_MODE_ALTERNATE 0x2u
#define GPIO_PULL_UP 0x1u
#define GPIO_AF2 0x2u /* alternate function 2: TIM3 to TIM5 */
/* The value of pin n's field in a register with 2 bits a pin (MODER, PUPDR) or 4 (AFRL). */
#define GPIO_FIELD2(pin, value) ((uint32_t)(value) << (2u * (pin)))
#define GPIO_FIELD4(pin, value) ((uint32_t)(value) << (4u * (pin)))

/* TIM2 to TIM5 (RM0090 18.4.21 "TIMx register map") and TIM6/TIM7 (20.4.9 "TIM6 and TIM7
 * register map") share these offsets; the basic timers lack SMCR, CCMRx and CCER. */
#define TIM_CR1(base) STM32_REG((base) + 0x00u)
#define TIM_SMCR(base) STM32_REG((base) + 0x08u)
#define TIM_DIER(base) STM32_REG((base) + 0x0Cu)
#define TIM_SR(base) STM32_REG((base) + 0x10u)
#define TIM_EGR(base) STM32_REG((base) + 0x14u)
#define TIM_CCMR1(base) STM32_REG((base) + 0x18u)
#define TIM_CCER(base) STM32_REG((base) + 0x20u)
#define TIM_CNT(base) STM32_REG((base) + 0x24u)
#define TIM_PSC(base) STM32_REG((base) + 0x28u)
#define TIM_ARR(base) STM32_REG((base) + 0x2Cu)
#define TIM_CR1_CEN ((uint32_t)1u << 0u)
#define TIM_CR1_URS ((uint32_t)1u << 2u)           /* only counter overflow raises the update interrupt, not UG */
#define TIM_CR1_ARPE ((uint32_t)1u << 7u)          /* ARR is buffered */
#define TIM_DIER_UIE ((uint32_t)1u << 0u)
#define TIM_EGR_UG ((uint32_t)1u << 0u)
#define TIM_SMCR_SMS_ENCODER3 0x3u       /* encoder mode 3: count on both edges of TI1 and TI2 */
#define TIM_CCMR1_CC1S_TI1 ((uint32_t)0x1u << 0u)  /* IC1 on TI1 */
#define TIM_CCMR1_IC1F_N8 ((uint32_t)0x3u << 4u)   /* filter: 8 samples at f_CK_INT */
#define TIM_CCMR1_CC2S_TI2 ((uint32_t)0x1u << 8u)  /* IC2 on TI2 */
#define TIM_CCMR1_IC2F_N8 ((uint32_t)0x3u << 12u)

/* Interrupt position: RM0090 12.1.2, Table 61 "Vector table for STM32F405xx/07xx and STM32F415xx/17xx". */
#define TIM6_DAC_IRQN 54u

/* Cortex-M4 system control space: PM0214 sections 4.2 (NVIC) and 4.6.1 (CPACR). */
#define NVIC_ISER(n) STM32_REG(0xE000E100u + (4u * (n)))  /* set-enable, 32 interrupts a word */
#define NVIC_IPR(irq) STM32_REG8(0xE000E400u + (irq))  /* priority, upper 4 bits implemented */
#define SCB_CPACR STM32_REG(0xE000ED88u)
#define SCB_CPACR_CP10_CP11_FULL ((uint32_t)0xFu << 20u)

#endif /* STM32F407_REGS_H */
