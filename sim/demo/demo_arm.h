/* demo_arm: a hand-written armctl_model for sim/models/demo_vertical2.xml.
 *
 * TEMPORARY: codegen/ will generate this descriptor (and much more) from the
 * same XML; until then this file carries the arm's gravity torque g(q) in
 * closed form so `make demo` can run a model-based controller that does not
 * ask MuJoCo (the plant) for its model. Only name, ndof, the joint tables,
 * gravity and g are filled in; T, J, dJ, M, C, Cdq and osc_terms are NULL.
 * The constants below must match the XML; sim/demo/demo_gcheck.c checks g
 * against MuJoCo's qfrc_bias at dq = 0 (tests/python/test_demo.py runs it). */
#ifndef DEMO_ARM_H
#define DEMO_ARM_H

#include "armctl/model.h"

/* Geometry and inertia, identical to demo_vertical2.xml (SI units). */
#define DEMO_ARM_L1  0.40   /* shoulder -> elbow, m */
#define DEMO_ARM_C1  0.20   /* shoulder -> link1 COM, m */
#define DEMO_ARM_M1  1.5    /* link1 mass, kg */
#define DEMO_ARM_L2  0.35   /* elbow -> EE site, m */
#define DEMO_ARM_C2  0.175  /* elbow -> link2 COM, m */
#define DEMO_ARM_M2  1.0    /* link2 mass, kg */
#define DEMO_ARM_G   9.81   /* |gravity|, m/s^2, along -z */

/* The descriptor (read-only). */
extern const armctl_model demo_vertical2_model;

/* Holding torque against gravity, +g convention (= qfrc_bias at dq = 0).
 * q: 2 (shoulder, elbow; rad, q > 0 lifts the link). g: 2, N.m. */
void demo_vertical2_g(const double *q /* 2 */, double *g /* 2 */);

#endif
