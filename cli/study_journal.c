/* Journal lines: "INDEX CHECKSUM ROW\n", the checksum FNV-1a (32 bits) of "INDEX ROW". The first
 * line names the study: "dosesim-sweep-journal 1 study=FINGERPRINT designs=N shard=K/M". The
 * journal is opened with O_NOFOLLOW and must be a regular file, so a symlink or a device put in
 * its place is never written through. */
#include "study_journal.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "diag.h"

#ifndef O_NOFOLLOW
#define O_NOFOLLOW 0
#endif
#ifndef O_CLOEXEC
#define O_CLOEXEC 0
#endif

static uint32_t checksum(size_t index, const char *text)
{
    char head[32];
    snprintf(head, sizeof head, "%zu ", index);
    uint32_t h = 0x811C9DC5u;
    for (const unsigned char *p = (const unsigned char *)head; *p; p++) h = (h ^ *p) * 0x01000193u;
    for (const unsigned char *p = (const unsigned char *)text; *p; p++) h = (h ^ *p) * 0x01000193u;
    return h;
}

static void header(const study_t *s, char *out, size_t size)
{
    snprintf(out, size, "dosesim-sweep-journal 1 study=%s designs=%zu shard=%zu/%zu\n", s->fingerprint,
             s->table.ndesigns, s->shard_k + 1, s->shard_m);
}

static int write_all(int fd, const char *text, size_t len)
{
    while (len > 0) {
        ssize_t n = write(fd, text, len);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return -1;
        text += n, len -= (size_t)n;
    }
    return 0;
}

static int create(journal_t *j, const study_t *s)
{
    j->fd = open(j->path, O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (j->fd < 0 && errno == EEXIST) {
        diag_error("'%s' holds the journal of an unfinished sweep: add --resume to go on with it, or remove it",
                   j->path);
        return EXIT_USAGE;
    }
    if (j->fd < 0) {
        diag_error("cannot write '%s': %s", j->path, strerror(errno));
        return EXIT_USAGE;
    }
    char line[160];
    header(s, line, sizeof line);
    if (write_all(j->fd, line, strlen(line)) != 0) {
        diag_error("cannot write '%s': %s", j->path, strerror(errno));
        close(j->fd), unlink(j->path);
        j->fd = -1;
        return EXIT_IO;
    }
    return EXIT_DONE;
}

/* "INDEX CHECKSUM ROW" (line end removed): the row's index and text, or -1. */
static int parse_line(char *line, const study_t *s, size_t *index, char **text)
{
    char *end;
    errno = 0;
    unsigned long long i = strtoull(line, &end, 10);
    if (end == line || *end != ' ' || errno != 0) return -1;
    char *sum_text = end + 1;
    unsigned long sum = strtoul(sum_text, &end, 16);
    if (end != sum_text + 8 || *end != ' ') return -1;
    *text = end + 1;
    *index = (size_t)i;
    if (i >= s->table.ndesigns || (*index - s->shard_k) % s->shard_m != 0 || *index < s->shard_k) return -1;
    return checksum(*index, *text) == (uint32_t)sum ? 0 : -1;
}

static int load(journal_t *j, const study_t *s, journal_row_fn on_row, void *user)
{
    int fd = dup(j->fd);
    FILE *f = fd >= 0 ? fdopen(fd, "r") : NULL;
    if (f == NULL) {
        if (fd >= 0) close(fd);
        diag_error("cannot read '%s': %s", j->path, strerror(errno));
        return EXIT_IO;
    }
    char *line = NULL;
    size_t capacity = 0;
    ssize_t len = getline(&line, &capacity, f);
    char expected[160];
    header(s, expected, sizeof expected);
    int rc = EXIT_DONE;
    if (len <= 0 || strncmp(line, "dosesim-sweep-journal 1 ", 24) != 0) {
        diag_error("'%s' is not the journal of a dosesim sweep; not touched", j->path);
        rc = EXIT_USAGE;
    } else if (strcmp(line, expected) != 0) {
        diag_error("--resume: '%s' is the journal of a different study (other designs, base parameters, cycles, "
                   "step cap, format or shard); remove it or choose another --out", j->path);
        rc = EXIT_USAGE;
    }
    off_t good_end = len > 0 ? (off_t)len : 0;
    while (rc == EXIT_DONE && (len = getline(&line, &capacity, f)) > 0) {
        if (line[len - 1] != '\n') break; /* cut short by a crash: dropped below */
        off_t next = good_end + (off_t)len;
        line[len - 1] = '\0';
        size_t index;
        char *text;
        if (parse_line(line, s, &index, &text) == 0) {
            char *copy = strdup(text);
            if (copy == NULL || on_row(index, copy, user) != 0) {
                diag_error("out of memory reading '%s'", j->path);
                rc = EXIT_IO;
            }
        }
        good_end = next;
    }
    free(line);
    fclose(f);
    if (rc == EXIT_DONE && ftruncate(j->fd, good_end) != 0) {
        diag_error("cannot write '%s': %s", j->path, strerror(errno));
        rc = EXIT_IO;
    }
    return rc;
}

int journal_open(journal_t *j, const study_t *s, int resume, journal_row_fn on_row, void *user)
{
    j->fd = -1;
    size_t n = strlen(s->out_path) + sizeof ".journal";
    if ((j->path = malloc(n)) == NULL) {
        diag_error("out of memory");
        return EXIT_IO;
    }
    snprintf(j->path, n, "%s.journal", s->out_path);
    if (!resume) return create(j, s);
    j->fd = open(j->path, O_RDWR | O_APPEND | O_NOFOLLOW | O_CLOEXEC);
    if (j->fd < 0 && errno == ENOENT) return create(j, s); /* nothing done yet: a fresh start */
    if (j->fd < 0) {
        diag_error("--resume: cannot open '%s': %s", j->path, strerror(errno));
        return EXIT_USAGE;
    }
    struct stat st;
    if (fstat(j->fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        diag_error("--resume: '%s' is not a regular file; not touched", j->path);
        close(j->fd);
        j->fd = -1;
        return EXIT_USAGE;
    }
    int rc = load(j, s, on_row, user);
    if (rc != EXIT_DONE) {
        close(j->fd);
        j->fd = -1;
    }
    return rc;
}

int journal_append(journal_t *j, size_t index, const char *text)
{
    if (j->fd < 0) return -1;
    size_t len = strlen(text);
    char *line = malloc(len + 48);
    if (line == NULL) return -1;
    int n = snprintf(line, len + 48, "%zu %08lx %s\n", index, (unsigned long)checksum(index, text), text);
    int rc = write_all(j->fd, line, (size_t)n);
    free(line);
    if (rc != 0) {
        diag_error("cannot write '%s': %s; the sweep goes on, but an interruption now loses its rows", j->path,
                   strerror(errno));
        close(j->fd);
        j->fd = -1;
    }
    return rc;
}

void journal_close(journal_t *j, int remove)
{
    if (j->fd >= 0) close(j->fd);
    j->fd = -1;
    if (remove && j->path != NULL) unlink(j->path);
    free(j->path);
    j->path = NULL;
}
