/* fake_script: the torque script shared by the lockstep fake controller
 * (fake_ctrl.c) and the in-process MuJoCo reference (mj_ref.c), so both
 * apply exactly the same torques: tau(k) answers the state of seq k.
 * Multiples of 1/8 N.m in [-2.5, 2.5] (exact in binary), no libm. */
#ifndef FAKE_SCRIPT_H
#define FAKE_SCRIPT_H

#include <stdint.h>

static inline void fake_script_tau(int64_t k, int n, double *tau /* n */)
{
    for (int i = 0; i < n; i++)
        tau[i] = (double)((k * 7 + i * 13) % 41 - 20) / 8.0;
}

#endif
