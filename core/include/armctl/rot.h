/* armctl_rot: orientation maths in abr_control's conventions.
 *
 * Quaternions are double[4] = [w, x, y, z], Hamilton product, so that
 * R(a (x) b) = R(a) R(b). Rotation matrices are double[9], row-major.
 * Euler axis codes are the 24 codes of Gohlke's transformations ("sxyz" ...
 * "rzyz", listed in armctl/xmacro.h): 'r' = rotating axes, 'rxyz' gives R = Rx(a) Ry(b) Rz(c);
 * 's' = static axes, 'sxyz' gives R = Rz(c) Ry(b) Rx(a).
 * Matrix -> quaternion results have w >= 0. Functions taking untrusted input
 * return armctl_status (ARMCTL_ENONFINITE on NaN/Inf, ARMCTL_EINVAL on an
 * unknown axis code or a zero quaternion/axis where a direction is required).
 * All outputs may alias inputs of the same shape unless stated otherwise.
 * No heap, no static mutable state; every function is thread-safe. */
#ifndef ARMCTL_ROT_H
#define ARMCTL_ROT_H

#include <stddef.h>

#include "armctl/status.h"

/* pi to full double precision (M_PI is not C99): the one definition the
 * core, the demo and the tests use. */
#define ARMCTL_PI 3.14159265358979323846

/* Number of Euler axis codes (the length of ARMCTL_ROT_AXES_LIST in
 * armctl/xmacro.h, checked by rot.c); valid ids are 0 .. ARMCTL_ROT_NAXES-1. */
#define ARMCTL_ROT_NAXES 24

/* Angle a (rad) wrapped to [-pi, pi), abr_control's range; a already in that
 * range is returned unchanged (bit for bit). NaN for NaN or infinite a. */
double armctl_rot_wrap_angle(double a);
/* Hamilton product out = a (x) b; out may alias a or b. */
void armctl_rot_quat_mul(const double a[4], const double b[4], double out[4]);
/* Conjugate out = [w, -x, -y, -z]; out may alias q. */
void armctl_rot_quat_conj(const double q[4], double out[4]);
/* Normalise q into out; ARMCTL_EINVAL if |q| is zero, ARMCTL_ENONFINITE on NaN/Inf. */
int armctl_rot_quat_normalize(const double q[4], double out[4]);
/* Rotation matrix (row-major 3x3) of q; q is normalised on the fly, at any
 * scale (a zero q gives I, a NaN or Inf entry an all-NaN R). */
void armctl_rot_quat_to_mat(const double q[4], double R[9]);
/* Unit quaternion with w >= 0 of a rotation matrix (Shepperd's branch on the
 * largest of trace and diagonal); ARMCTL_ENONFINITE on NaN/Inf. R is not
 * checked for orthonormality: other input gives some unit quaternion. */
int armctl_rot_mat_to_quat(const double R[9], double q[4]);
/* Parse an axis code ("rxyz", "sxyz", ...) into an opaque id >= 0; ARMCTL_EINVAL if unknown or NULL. */
int armctl_rot_axes_from_string(const char *code);
/* The same for the len bytes at code, which need not end with a NUL: for
 * callers that hold a length (a Python string, a message field), so that
 * "rxyz\0junk" (len 9) is rejected rather than read as "rxyz". */
int armctl_rot_axes_from_chars(const char *code, size_t len);
/* Static name ("sxyz" ...) of an axis id; NULL if the id is not valid. */
const char *armctl_rot_axes_name(int axes);
/* Rotation matrix of Euler angles e (rad) under axis code id `axes`;
 * ARMCTL_EINVAL on a bad id, ARMCTL_ENONFINITE on NaN/Inf angles. */
int armctl_rot_euler_to_mat(const double e[3], int axes, double R[9]);
/* Euler angles (rad) under `axes` of a rotation matrix (gimbal lock handled as
 * transformations.py does: third angle 0 when the middle axis is degenerate). */
int armctl_rot_mat_to_euler(const double R[9], int axes, double e[3]);
/* Quaternion (w >= 0) of Euler angles under `axes`. */
int armctl_rot_euler_to_quat(const double e[3], int axes, double q[4]);
/* Euler angles under `axes` of a quaternion (normalised first; zero q -> ARMCTL_EINVAL). */
int armctl_rot_quat_to_euler(const double q[4], int axes, double e[3]);
/* Spherical linear interpolation along the shorter arc, f in [0, 1]:
 * f = 0 gives q0, f = 1 gives q1 (bit for bit if unit, else normalised), the
 * same rotation (q1 = +-q0) gives q0, nearly equal inputs are interpolated to
 * full accuracy however small the angle, and q1's sign never matters (the
 * shorter path is taken). Inputs are
 * normalised first. ARMCTL_EINVAL if f is outside [0, 1] or a q is zero. */
int armctl_rot_slerp(const double q0[4], const double q1[4], double f, double out[4]);
/* Angle (rad, in [0, pi]) of the rotation taking q0 to q1 (inputs normalised;
 * sign-insensitive, accurate for tiny angles). NaN if an input is NaN or zero. */
double armctl_rot_quat_angle(const double q0[4], const double q1[4]);
/* Quaternion of a rotation by `angle` rad about `axis` (normalised here);
 * a zero axis is allowed only with angle 0 (-> identity), else ARMCTL_EINVAL. */
int armctl_rot_quat_from_axis_angle(const double axis[3], double angle, double q[4]);
/* Quaternion of a rotation vector v = angle * unit axis (rad); exact series
 * near |v| = 0, so v = 0 gives the identity. */
int armctl_rot_quat_from_rotvec(const double v[3], double q[4]);
/* Rotation vector (axis * angle, angle in [0, pi]) of q (normalised first,
 * sign chosen so the angle is the shorter one); series near the identity. */
int armctl_rot_quat_to_rotvec(const double q[4], double v[3]);

#endif
