/* keyfile_dump FILE: print a GLib key-file as JSON, {"group": {"key": "value"}},
 * the values as GLib reads them (g_key_file_get_value: raw, escapes kept,
 * whitespace around '=' dropped). tests/hil/test_hil.py checks that hil.py's
 * configparser reading of every scenario file is the same as GLib's. */
#include <glib.h>
#include <stdio.h>

static void put_json_string(const char *s)
{
    putchar('"');
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            printf("\\%c", *s);
        else if ((unsigned char)*s < 0x20)
            printf("\\u%04x", (unsigned)(unsigned char)*s);
        else
            putchar(*s);
    }
    putchar('"');
}

int main(int argc, char **argv)
{
    GKeyFile *kf = g_key_file_new();
    GError *err = NULL;
    gchar **groups;
    gsize ng, i;
    if (argc != 2) {
        fprintf(stderr, "usage: keyfile_dump FILE\n");
        return 2;
    }
    if (!g_key_file_load_from_file(kf, argv[1], G_KEY_FILE_NONE, &err)) {
        fprintf(stderr, "keyfile_dump: %s: %s\n", argv[1], err->message);
        return 1;
    }
    groups = g_key_file_get_groups(kf, &ng);
    putchar('{');
    for (i = 0; i < ng; i++) {
        gsize nk, k;
        gchar **keys = g_key_file_get_keys(kf, groups[i], &nk, NULL);
        printf(i ? ", " : "");
        put_json_string(groups[i]);
        printf(": {");
        for (k = 0; k < nk; k++) {
            gchar *v = g_key_file_get_value(kf, groups[i], keys[k], NULL);
            printf(k ? ", " : "");
            put_json_string(keys[k]);
            printf(": ");
            put_json_string(v ? v : "");
            g_free(v);
        }
        putchar('}');
        g_strfreev(keys);
    }
    printf("}\n");
    g_strfreev(groups);
    g_key_file_free(kf);
    return 0;
}
