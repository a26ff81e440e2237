/* auth_tool: core/daemon/msg_auth from the command line, so Python tests can
 * check that C and armctl.auth (Python) interoperate both ways
 * (tests/python/test_auth_interop.py). Test support only.
 *
 *   auth_tool sign   KEYFILE CHANNEL SENDER NOW_US   stdin: buffer -> stdout: signed buffer
 *   auth_tool verify KEYFILE CHANNEL NOW_US          stdin: buffer -> exit 0 ok, 1 rejected
 * Exit 2 for bad arguments or an unusable key file (message on stderr). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armctl/status.h"
#include "msg_auth.h"

int main(int argc, char **argv)
{
    static unsigned char buf[1 << 16];
    char err[512];
    armctl_auth a, k;
    size_t len;
    int sign = argc == 6 && !strcmp(argv[1], "sign"), verify = argc == 5 && !strcmp(argv[1], "verify");
    if (!sign && !verify) {
        fprintf(stderr, "usage: auth_tool sign KEYFILE CHANNEL SENDER NOW_US | verify KEYFILE CHANNEL NOW_US\n");
        return 2;
    }
    if (armctl_auth_load_key(&k, argv[2], err, sizeof err)) {
        fprintf(stderr, "auth_tool: %s\n", err);
        return 2;
    }
    len = fread(buf, 1, sizeof buf, stdin);
    if (sign) {
        armctl_auth_init(&a, k.key, strtoll(argv[4], NULL, 0));
        if (armctl_auth_sign(&a, argv[3], buf, len, strtoll(argv[5], NULL, 0))) {
            fprintf(stderr, "auth_tool: %zu bytes cannot be signed\n", len);
            return 2;
        }
        fwrite(buf, 1, len, stdout);
        return 0;
    }
    return armctl_auth_verify(&k, argv[3], buf, len, strtoll(argv[4], NULL, 0), NULL) == ARMCTL_OK ? 0 : 1;
}
