/* demo_arm: closed-form gravity torque of the demo two-link vertical arm.
 *
 * TEMPORARY until codegen generates the descriptor from demo_vertical2.xml.
 * Trade-off: hand-derived, so it is only trusted because demo_gcheck compares
 * it with MuJoCo on random configurations.
 *
 * Derivation. Both hinges have axis -y, so a link at absolute angle a points
 * along (cos a, 0, sin a) in world x-z. With a1 = q1 and a2 = q1 + q2 the COM
 * heights above the shoulder are z1 = C1 sin a1 and z2 = L1 sin a1 + C2 sin a2,
 * the potential is V = G (M1 z1 + M2 z2), and the holding torque is dV/dq:
 *   g1 = G (M1 C1 cos a1 + M2 (L1 cos a1 + C2 cos a2))
 *   g2 = G  M2 C2 cos a2 */
#include "demo_arm.h"

#include <math.h>
#include <stddef.h>

void demo_vertical2_g(const double *q, double *g)
{
    double c1 = cos(q[0]);         /* cos a1 */
    double c12 = cos(q[0] + q[1]); /* cos a2 */
    g[1] = DEMO_ARM_G * DEMO_ARM_M2 * DEMO_ARM_C2 * c12;
    g[0] = DEMO_ARM_G * (DEMO_ARM_M1 * DEMO_ARM_C1 + DEMO_ARM_M2 * DEMO_ARM_L1) * c1 + g[1];
}

static const char *const demo_joint_names[2] = {"shoulder", "elbow"};
static const int demo_joint_types[2] = {ARMCTL_JOINT_HINGE, ARMCTL_JOINT_HINGE};
static const int demo_joint_limited[2] = {0, 0};
static const double demo_q_min[2] = {-3.141592653589793, -3.141592653589793};
static const double demo_q_max[2] = {3.141592653589793, 3.141592653589793};
static const double demo_tau_max[2] = {20.0, 10.0};   /* = actuator ctrlrange */
static const double demo_q_rest[2] = {0.0, 0.0};
static const double demo_armature[2] = {0.0, 0.0};
static const double demo_damping[2] = {0.05, 0.05};

const armctl_model demo_vertical2_model = {
    "demo_vertical2",
    "sim/models/demo_vertical2.xml",
    "hand-written (sim/demo/demo_arm.c)",
    2,                    /* ndof */
    0,                    /* nframes: no frame functions yet */
    -1,                   /* ee_frame */
    NULL, NULL,           /* frame_names, frame_kinds */
    demo_joint_names, demo_joint_types, demo_joint_limited,
    demo_q_min, demo_q_max, demo_tau_max, demo_q_rest, demo_armature, demo_damping,
    {0.0, 0.0, -DEMO_ARM_G},
    NULL, NULL, NULL, NULL,   /* T, J, dJ, M */
    demo_vertical2_g,
    NULL, NULL, NULL          /* C, Cdq, osc_terms */
};
