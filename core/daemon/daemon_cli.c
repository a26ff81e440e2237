/* daemon_cli: armctld's command line. Every option is `--name VALUE` (or a
 * bare flag) and is applied by armctld_config_set, the same setter the
 * config file uses; --config FILE is read before every other option so the
 * command line always overrides the file, wherever --config appears. */
#include <stdio.h>
#include <string.h>

#include "daemon.h"

void armctld_cli_usage(FILE *f)
{
    fprintf(f,
        "usage: armctld --arm NAME|MODEL_FILE|libNAME.so [options]\n"
        "\n"
        "The armctl control daemon: reads <P>_STATE, answers every state with a COMMAND\n"
        "(joint torques), follows TARGETs and PATHs, and publishes STATUS (10 Hz and on every\n"
        "mode change) and INFO (start, 1 Hz, on change). Channels and rules: lcmtypes/README.md.\n"
        "\n"
        "  --arm SPEC            a shipped arm NAME ($ARMCTL_BUILD/arms/NAME/libNAME.so), a\n"
        "                        generated libNAME.so, or a model file (MJCF .xml, URDF, DH\n"
        "                        .dh.toml) generated once through armctl.arms' cache\n"
        "  --controller C        osc (default), joint, sliding or floating; a TARGET it cannot use\n"
        "                        is rejected (invalid): osc task targets, joint joint targets,\n"
        "                        sliding either (task: position only, ctrlr_dof xyz), floating none\n"
        "  --prefix P            channel prefix (default: the arm name in capitals)\n"
        "  --clock C             realtime (default: a loop at --rate on CLOCK_MONOTONIC) or\n"
        "                        lockstep (one COMMAND per STATE, control on the state's utime)\n"
        "  --rate HZ             control rate, Hz (default 1000; lockstep: the states' rate)\n"
        "  --lcm-url URL         LCM provider (default $LCM_DEFAULT_URL, else LCM's default)\n"
        "  --key FILE            authenticate every message (lcmtypes/README.md \"Authentication\"):\n"
        "                        FILE holds 32 raw key bytes, mode 600 (python -m armctl.auth keygen);\n"
        "                        inputs without a valid MAC/counter are dropped (REASON_AUTH)\n"
        "  --config FILE         GKeyFile with group [armctld] and these option names as keys\n"
        "                        (examples: core/daemon/examples/); the command line overrides it\n"
        "\n");
    fprintf(f,
        "Gains (a GAINS message replaces them all at run time; INFO shows those in effect):\n"
        "  --kp K --ko K --kv K  OSC position / orientation stiffness (1/s^2) and damping (1/s);\n"
        "                        default kp 100, ko 100, kv 20\n"
        "  --ki K                OSC integral gain (default 0)\n"
        "  --vmax V,W|off        OSC velocity limit m/s,rad/s (default off)\n"
        "  --null-damping-kv K   Damping null-space task u = -kv M dq (default 10; 0 = off);\n"
        "                        also the damping of IDLE's gravity compensation\n"
        "  --null-rest-kp K      RestingConfig null-space task stiffness (default 0 = off)\n"
        "  --null-rest-kv K      ... and damping (default 0)\n"
        "  --rest-q Q1,Q2,...    rest angles, rad (default the model's rest configuration)\n"
        "  --rest-mask M1,...    0/1 per joint of --rest-q: where a rest angle applies (default all)\n"
        "  --joint-kp K          Joint controller stiffness (default 100)\n"
        "  --joint-kv K          Joint controller damping (default 20)\n"
        "  --sliding-kd K        Sliding gain on the surface s (default 160, N.m.s/rad)\n"
        "  --sliding-lambda L    Sliding surface bandwidth lambda (default 5, 1/s; abr_control's 30\n"
        "                        drives a 0.3 m step at up to 3.9 m/s and swings a UR5's wrist\n"
        "                        0.6 rad; 5: 1.2 m/s, 0.08 rad, reached in 1.2 s)\n"
        "  --sliding-damping D   inertia (default): kd s applied as (kd / rho) M s, rho = max row\n"
        "                        sum of |M| >= the largest inertia, so every direction of s decays\n"
        "                        at kd / rho (a UR5: 55 /s) and a 1 ms step stays stable;\n"
        "                        scalar: abr_control's kd s, unstable on a UR5 at kd 160 (its last\n"
        "                        link's 1.3e-4 kg m^2) and too slow to reach at a stable kd\n"
        "  --ctrlr-dof SET       task DOF a TARGET / PATH may control, letters of xyzabg\n"
        "                        (default xyzabg; a target asking for more is rejected, invalid)\n"
        "\n");
    fprintf(f,
        "Avoidance (OSC only; not in GAINS: set here or in the config file):\n"
        "  OBSTACLES spheres feed AvoidObstacles (abr_control's potential field on every link\n"
        "  segment), added to the OSC's torque (through its null space it could not move the\n"
        "  controlled point off a way through a sphere).\n"
        "  --obstacle-threshold D  field range, m (default 0.2, abr_control's); a target nearer a\n"
        "                          sphere's surface than this has the field's equilibrium off it\n"
        "                          (a UR5 0.3 m reach past a 5 cm sphere: 11 cm short at 0.2,\n"
        "                          within 3 mm at 0.08, measured)\n"
        "  --obstacle-gain G       field gain (default 20)\n"
        "  --obstacle-max T        clip of its torque, N.m (default 500)\n"
        "  --obstacles-in-null-space  filter it through the OSC's null space instead\n"
        "  --joint-limits          AvoidJointLimits in the OSC's null space, on the model's limits\n"
        "                          (default off)\n"
        "  --joint-limits-tau T    its max_torque, N.m (default 10)\n"
        "  --joint-limits-gradient its gradient option (default off)\n"
        "\n");
    fprintf(f,
        "Safety (DESIGN.md \"Safety\"):\n"
        "  --tau-max T|T1,...    torque limit, N.m, one for all joints or one per joint, at most\n"
        "                        the model's (default the model's tau_max)\n"
        "  --tau-rate-max R      torque rate limit, N.m/s per joint (default 20000)\n"
        "  --stale-ms MS         no new valid STATE for MS ms of wall time -> HOLD (fault\n"
        "                        STATE_STALE); default 50 realtime, 500 lockstep (a loaded\n"
        "                        machine may pause a simulator for tens of ms)\n"
        "  --recovery-ticks N    fresh valid ticks before leaving HOLD (default 100)\n"
        "  --ramp-ticks N        ticks over which torque ramps back in after HOLD (default 200)\n"
        "  --limit-margin R      q beyond the model's joint limits by more than R rad -> HOLD\n"
        "                        (default 0.05; MuJoCo's soft limits let q pass slightly)\n"
        "  --max-overruns N      N consecutive tick overruns -> HOLD (default 0 = never)\n"
        "\n");
    fprintf(f,
        "Process:\n"
        "  --sched-fifo PRIO     realtime: ask for SCHED_FIFO at PRIO (a warning if not permitted)\n"
        "  --mlock               mlockall(MCL_CURRENT|MCL_FUTURE) (a warning if not permitted)\n"
        "  --duration S          exit after S seconds of control clock (default: until a signal)\n"
        "  --jitter-histogram F  realtime: at exit, write the whole run's wake-up jitter histogram\n"
        "                        to F (\"jitter_us count\" lines, 1 us bins; STATUS covers a window)\n"
        "  --quiet               no start/exit lines on stderr\n"
        "  --help                this text\n"
        "\n");
    fprintf(f,
        "Modes: IDLE (no target: gravity compensation plus damping), RUNNING, HOLD (stale state,\n"
        "non-finite output, q outside the limits, controller error: HOLD commands; a stale HOLD\n"
        "ends by itself after --recovery-ticks fresh ticks, any other after CONTROL clear_fault\n"
        "and then those ticks; the fault stays latched until clear_fault), STOPPED (CONTROL stop).\n"
        "SIGINT/SIGTERM: a final HOLD command and STATUS, then exit 0.\n");
}

int armctld_cli_parse(int argc, char **argv, armctld_config *c)
{
    char err[ARMCTLD_ERRLEN];
    armctld_config_default(c);
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            armctld_cli_usage(stdout);
            return 1;
        }
    }
    /* the file first, so that the command line overrides it */
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--config")) {
            if (i + 1 >= argc) {
                fprintf(stderr, "armctld: --config needs a file (see --help)\n");
                return 2;
            }
            if (armctld_config_load(c, argv[i + 1], err, sizeof err)) {
                fprintf(stderr, "armctld: %s\n", err);
                return 2;
            }
        }
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (strncmp(a, "--", 2) || !a[2]) {
            fprintf(stderr, "armctld: unexpected argument '%s' (options are --name VALUE; see --help)\n", a);
            return 2;
        }
        if (!strcmp(a, "--config")) {
            i++;
            continue;
        }
        if (armctld_config_is_flag(a + 2)) {
            v = NULL;
        } else {
            if (i + 1 >= argc) {
                if (armctld_config_set(c, a + 2, "", err, sizeof err) && strstr(err, "unknown"))
                    fprintf(stderr, "armctld: %s\n", err);
                else
                    fprintf(stderr, "armctld: %s needs a value (see --help)\n", a);
                return 2;
            }
            v = argv[++i];
        }
        if (armctld_config_set(c, a + 2, v, err, sizeof err)) {
            fprintf(stderr, "armctld: %s\n", err);
            return 2;
        }
    }
    if (!c->arm[0]) {
        fprintf(stderr, "armctld: --arm is required (see --help)\n");
        return 2;
    }
    if (!c->stale_set)
        c->stale_ms = c->lockstep ? 500 : 50;
    return 0;
}
