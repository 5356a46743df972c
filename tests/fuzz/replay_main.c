/* Replays the saved corpus of a fuzz target without libFuzzer: every file in
   tests/fuzz/corpus/<target>/ (target = this program's name) is one test. A crash,
   sanitizer report or hang fails the run (tests/run_tests.sh notices). */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int main(int argc, char **argv) {
    char dir[1024];
    const char *name = strrchr(argv[0], '/');
    DIR *d;
    struct dirent *e;
    int passed = 0;
    name = name ? name + 1 : argv[0];
    snprintf(dir, sizeof dir, "%s/%s", argc > 2 ? argv[2] : "tests/fuzz/corpus", name);
    d = opendir(dir);
    if (!d) {
        printf("no corpus at %s\n0 passed, 1 failed\n", dir);
        return 1;
    }
    while ((e = readdir(d)) != NULL) {
        char path[2048];
        FILE *f;
        long size;
        uint8_t *buf;
        if (e->d_name[0] == '.') continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        f = fopen(path, "rb");
        if (!f) continue;
        fseek(f, 0, SEEK_END);
        size = ftell(f);
        fseek(f, 0, SEEK_SET);
        buf = (uint8_t *)malloc((size_t)size + 1);
        if (!buf || fread(buf, 1, (size_t)size, f) != (size_t)size) {
            fclose(f);
            free(buf);
            printf("cannot read %s\n0 passed, 1 failed\n", path);
            return 1;
        }
        fclose(f);
        LLVMFuzzerTestOneInput(buf, (size_t)size);
        free(buf);
        passed++;
    }
    closedir(d);
    printf("%s: %d corpus files replayed\n%d passed, 0 failed\n", name, passed, passed);
    return 0;
}
