/* avatarin: a humanoid glTF file (VRM 1.0 or 0.x, formats/gltfin.h) made
 * into a stored avatar. The file is read and checked to be signable on
 * before anything is written: the collision shapes fit to its skin
 * (engine/collide.h) and every body site of the notation is found on it
 * (engine/body.h). Its id is made from its name (lower-case letters,
 * digits and '-', a number added when taken). Signs are synthesised for it
 * from its own proportions when first asked for, as for every avatar
 * whose motions are not stored yet. */
#ifndef ZHEST_AVATARIN_H
#define ZHEST_AVATARIN_H

#include <stddef.h>
#include <stdint.h>

#include "formats/gltfin.h"
#include "store/store.h"

/* The most avatars a database keeps (the daemon loads them all). */
#define AVATARIN_MAX 16

/* Reads GLB `data` (len bytes) as an avatar called `name` (UTF-8, at most
 * AVATAR_NAME_MAX - 1 bytes) and stores it, in one transaction. On success
 * *out is the stored avatar (avatar_free), revision 1. Returns 0; -EINVAL
 * or -EFBIG with *fault naming the field (the file's, or "name"); -ENOSPC
 * with *fault when AVATARIN_MAX avatars are stored; -ENOMEM; or the
 * store's error. Nothing is written on failure. */
int avatarin_import(struct store *st, const uint8_t *data, size_t len, const char *name,
                    struct avatar *out, struct gltf_fault *fault);

#endif
