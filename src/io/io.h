/* io.h — the output folder of a run and its streamed files.
 *
 * A run writes into DIR.partial/ while it works; btw_outdir_commit() renames
 * it to DIR/ only when everything was written, so a folder named DIR is
 * always complete.  DIR.partial/FAILED is written when the folder is opened
 * ("has not finished") and rewritten with the error message when the run
 * fails, is interrupted, or a write fails; a commit removes it.  So a folder
 * named DIR.partial always says why it is not complete, even after a full
 * disk or a kill.
 *
 * btwsim removes only what it can prove it wrote (docs/outputs-folder.md):
 * every folder it writes holds a MANIFEST whose first line is btwsim's
 * signature and which lists each file before it is created.  An existing
 * DIR or DIR.partial is removed only when it is a real folder (not a
 * symbolic link) holding a btwsim MANIFEST and nothing but the regular files
 * it lists, and whose MANIFEST no running btwsim holds locked (a run locks
 * its own until it ends); then exactly those files, the MANIFEST and the
 * empty folder go.
 * Anything else is refused (BTW_EINVAL at open, before any work; BTW_EIO at
 * commit, when the folder changed during the run), and so are an empty name,
 * a name ending in "." or "..", "/", the current folder or one above it, the
 * home folder, and a DIR whose parent folder does not exist.
 *
 * Every file opened through btw_outdir_file() starts with the provenance
 * header: "# btwsim <version>", the command, the seed, the study file and the
 * effective configuration, each line behind '# ' so CSV readers skip it.
 */
#ifndef BTW_IO_H
#define BTW_IO_H

#include <stdint.h>
#include <stdio.h>

#include "core.h"

typedef struct btw_provenance {
  const char *command;     /* e.g. "traffic" */
  const char *study_file;  /* may be NULL */
  const char *config_text; /* effective configuration, may be NULL */
  uint64_t seed;
} btw_provenance;

typedef struct btw_outdir btw_outdir;

/* Check DIR (trailing '/' ignored) and DIR.partial as above, remove a
 * btwsim DIR.partial, create a new one with MANIFEST, FAILED and PROVENANCE.
 * flags BTW_OUTDIR_FORCE (the program's --force): a DIR or DIR.partial that
 * is not btwsim's, or holds a file it did not write, is renamed to the first
 * free NAME.kept, NAME.kept.1, … with a warning instead of refused; nothing
 * is deleted either way. */
#define BTW_OUTDIR_FORCE 1u
int btw_outdir_open(btw_ctx *ctx, const char *final_path, const btw_provenance *prov, unsigned flags,
                    btw_outdir **out);
/* Open DIR.partial/<name> for writing, with the provenance header written.
 * `name` is a plain file name (letters, digits, '_', '-', '+', '.'; not
 * starting with '.').  The folder owns the FILE: do not fclose it;
 * commit/abort close it. */
FILE *btw_outdir_file(btw_ctx *ctx, btw_outdir *od, const char *name);
/* The same without the provenance header, for formats that cannot carry
 * '#' lines (JSON); the provenance is then the format's own business. */
FILE *btw_outdir_file_plain(btw_ctx *ctx, btw_outdir *od, const char *name);
/* Path of <name> inside the folder being written (malloc'ed), for a writer
 * that opens the file itself; lists <name> in the MANIFEST.  That writer
 * reports its own write errors. */
char *btw_outdir_path_of(btw_ctx *ctx, btw_outdir *od, const char *name);
/* fflush every open file; 0, or BTW_EIO "writing 'DIR.partial/NAME' failed:
 * REASON" naming the first file that failed.  Call it at a loop's progress
 * interval so a full disk stops the run at once, and before printing
 * results.  od may be NULL (0). */
int btw_outdir_check(btw_ctx *ctx, btw_outdir *od);
/* Close every file, check every write succeeded, replace an existing btwsim
 * DIR, rename to DIR.  On failure DIR.partial/FAILED holds the message (the
 * first failed write is the one named).  After a failed write every file
 * is cut back to its last complete line.  Frees od. */
int btw_outdir_commit(btw_ctx *ctx, btw_outdir *od);
/* Close every file, leave DIR.partial/FAILED with `reason` (after a failed
 * write, the files cut back to their last complete line).  Frees od. */
void btw_outdir_abort(btw_outdir *od, const char *reason);
const char *btw_outdir_final_path(const btw_outdir *od);

/* ---- checkpoints (btwsim run --resume) ---------------------------------- */
/* Write checkpoint `name` atomically: `write` fills DIR.partial/name.tmp,
 * which is flushed, fsync'ed and renamed over DIR.partial/name (then the
 * folder is fsync'ed), so the file named `name` is always a whole
 * checkpoint.  Both names must have been listed (btw_outdir_path_of) — at a
 * fixed point of the run, so the MANIFEST does not depend on when the
 * checkpoints happen. */
typedef int (*btw_outdir_writer)(btw_ctx *ctx, void *ud, FILE *f);
int btw_outdir_checkpoint(btw_ctx *ctx, btw_outdir *od, const char *name, btw_outdir_writer write, void *ud);
/* Into a checkpoint being written: every file the folder has open, with its
 * byte length now (after a flush), and the MANIFEST's length. */
int btw_outdir_save_lengths(btw_ctx *ctx, btw_outdir *od, FILE *f);
/* Take up DIR.partial again (DIR given as for open, or with ".partial"):
 * it must be a btwsim folder no running btwsim holds; it is locked and
 * nothing in it is changed yet.  BTW_EINVAL "... cannot be resumed: WHY"
 * otherwise (DIR complete already, no DIR.partial, not btwsim's, locked). */
int btw_outdir_resume(btw_ctx *ctx, const char *path, const btw_provenance *prov, btw_outdir **out);
/* DIR.partial/name opened for reading (NULL with BTW_EINVAL when absent). */
FILE *btw_outdir_read_checkpoint(btw_ctx *ctx, btw_outdir *od, const char *name);
/* From a checkpoint, after btw_outdir_save_lengths's block: files listed
 * after the checkpoint was written are removed, the MANIFEST and every
 * saved file are cut to their lengths and opened for appending (the folder
 * owns them again: btw_outdir_reopened gives a file's stream), FAILED says
 * again that the run has not finished. */
int btw_outdir_restore_lengths(btw_ctx *ctx, btw_outdir *od, FILE *f);
FILE *btw_outdir_reopened(btw_outdir *od, const char *name);
/* Unlock and forget a resumed folder that was not restored, changing
 * nothing in it.  Frees od (accepts NULL). */
void btw_outdir_release(btw_outdir *od);
/* Remove DIR.partial/name, a file the folder listed and does not hold open
 * (e.g. the last checkpoint, before the commit); 0 when absent. */
int btw_outdir_remove(btw_ctx *ctx, btw_outdir *od, const char *name);
const char *btw_outdir_partial_path(const btw_outdir *od);

/* Write the provenance header to any stream (e.g. stdout tables). */
void btw_provenance_write(FILE *f, const btw_provenance *prov);

/* JSON values of btwsim's outputs (summary.json, sweep.json): a string
 * quoted with '"', '\\' and every control byte and DEL escaped (NULL is
 * ""); a number with 9 significant digits, which a double read back keeps
 * to its float-level meaning, and null when not finite (JSON has no NaN). */
void btw_json_str(FILE *f, const char *s);
void btw_json_num(FILE *f, double v);

#endif /* BTW_IO_H */
