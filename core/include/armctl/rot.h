/* armctl_rot: orientation maths in abr_control's conventions.
 *
 * Quaternions are double[4] = [w, x, y, z], Hamilton product, so that
 * R(a (x) b) = R(a) R(b). Rotation matrices are double[9], row-major.
 * Euler axis codes are the 24 codes of Gohlke's transformations ("sxyz" ...
 * "rzyz"): 'r' = rotating axes, 'rxyz' gives R = Rx(a) Ry(b) Rz(c);
 * 's' = static axes, 'sxyz' gives R = Rz(c) Ry(b) Rx(a).
 * Matrix -> quaternion results have w >= 0. Functions taking untrusted input
 * return armctl_status (ARMCTL_ENONFINITE on NaN/Inf, ARMCTL_EINVAL on an
 * unknown axis code or a non-unit quaternion where a unit one is required). */
#ifndef ARMCTL_ROT_H
#define ARMCTL_ROT_H

#include "armctl/status.h"

/* Hamilton product out = a (x) b; out may alias a or b. */
void armctl_rot_quat_mul(const double a[4], const double b[4], double out[4]);
/* Conjugate out = [w, -x, -y, -z]; out may alias q. */
void armctl_rot_quat_conj(const double q[4], double out[4]);
/* Normalise q into out; ARMCTL_EINVAL if |q| is zero, ARMCTL_ENONFINITE on NaN/Inf. */
int armctl_rot_quat_normalize(const double q[4], double out[4]);
/* Rotation matrix (row-major 3x3) of a unit quaternion. */
void armctl_rot_quat_to_mat(const double q[4], double R[9]);
/* Unit quaternion with w >= 0 of a rotation matrix; ARMCTL_ENONFINITE on NaN/Inf. */
int armctl_rot_mat_to_quat(const double R[9], double q[4]);
/* Parse an axis code ("rxyz", "sxyz", ...) into an opaque id >= 0; ARMCTL_EINVAL if unknown. */
int armctl_rot_axes_from_string(const char *code);
/* Rotation matrix of Euler angles e (rad) under axis code id `axes`. */
int armctl_rot_euler_to_mat(const double e[3], int axes, double R[9]);
/* Euler angles (rad) under `axes` of a rotation matrix (gimbal lock handled as transformations.py does). */
int armctl_rot_mat_to_euler(const double R[9], int axes, double e[3]);
/* Quaternion (w >= 0) of Euler angles under `axes`. */
int armctl_rot_euler_to_quat(const double e[3], int axes, double q[4]);
/* Euler angles under `axes` of a unit quaternion. */
int armctl_rot_quat_to_euler(const double q[4], int axes, double e[3]);
/* Spherical linear interpolation along the shorter arc, f in [0, 1]:
 * f = 0 gives q0, f = 1 gives q1 (exactly), nearly equal inputs give q0,
 * antipodal inputs follow the shorter path. Inputs are normalised first. */
int armctl_rot_slerp(const double q0[4], const double q1[4], double f, double out[4]);
/* Angle (rad, in [0, pi]) of the rotation taking unit q0 to unit q1. */
double armctl_rot_quat_angle(const double q0[4], const double q1[4]);

#endif
