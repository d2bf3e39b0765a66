/* animix: look inside animation files, sample, mix, convert and see them.
 * main() only dispatches to the subcommands (cmd_*.c). */
#include <stdio.h>
#include <string.h>

#include "animix/assimp.h"
#include "cli.h"

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

static const command commands[] = {
    {"info", cmd_info, "list the animations, channels, skeletons and templates of a file"},
    {"sample", cmd_sample, "sample one animation at chosen times (CSV or JSON)"},
    {"mix", cmd_mix, "mix up to 8 animations with weights, templates, masks, sync"},
    {"convert", cmd_convert, "convert a file to the native .amx or .json format"},
    {"additive", cmd_additive, "make additive (delta) animations from a reference pose"},
    {"compress", cmd_compress, "compress an animation of a skeleton within stated errors (.amxc)"},
    {"plot", cmd_plot, "draw the curves of channels over time (PNG)"},
    {"render", cmd_render, "draw a contact sheet of skeleton poses over time (PNG)"},
    {"bench", cmd_bench, "time mixer evaluation and skeleton computation"},
    {"demo", cmd_demo, "show temporal, layer and per-bone blending (animix-demo.png)"},
};

static void print_usage(FILE *f)
{
    fprintf(f, "usage: animix <command> [options] FILE\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-8s %s\n", commands[i].name, commands[i].summary);
    fprintf(f,
            "\nInput formats: .amx, .json, .gltf, .glb, .bvh%s.\n"
            "glTF buffers are read from the file's folder only (every command: --allow-outside-paths).\n"
            "Exit status: 0 success, 1 data or I/O error, 2 usage error.\n"
            "Run 'animix <command> --help' for a command's options; see also animix(1).\n",
            amx_assimp_available() ? ", and every format Assimp reads (.fbx, .dae, ...)" : "");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "animix: missing command (see 'animix --help')\n");
        return CLI_EXIT_USAGE;
    }
    const char *name = argv[1];
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0 || strcmp(name, "help") == 0) {
        if (argc > 2 && strcmp(name, "help") == 0) {
            char help[] = "--help";
            char *help_argv[] = {argv[2], help, NULL};
            for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
                if (strcmp(commands[i].name, argv[2]) == 0)
                    return commands[i].run(2, help_argv);
            fprintf(stderr, "animix: unknown command '%s' (see 'animix --help')\n", argv[2]);
            return CLI_EXIT_USAGE;
        }
        print_usage(stdout);
        return CLI_EXIT_OK;
    }
    if (strcmp(name, "--version") == 0) {
        printf("animix %s\n", amx_version_string());
        return CLI_EXIT_OK;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(commands[i].name, name) == 0)
            return commands[i].run(argc - 1, argv + 1);
    fprintf(stderr, "animix: unknown command '%s' (see 'animix --help')\n", name);
    return CLI_EXIT_USAGE;
}
