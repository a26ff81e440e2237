/* alloc_count: malloc-counting wrappers for --wrap=malloc,calloc,realloc,free.
 * See alloc_count.h for how to link it and what it cannot see. The counters
 * are the one deliberate piece of static mutable state: an interposer has no
 * caller to own its memory. */
#include <stddef.h>
#include "alloc_count.h"

void *__real_malloc(size_t size);
void *__real_calloc(size_t nmemb, size_t size);
void *__real_realloc(void *ptr, size_t size);
void __real_free(void *ptr);

void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t nmemb, size_t size);
void *__wrap_realloc(void *ptr, size_t size);
void __wrap_free(void *ptr);

static long n_alloc;  /* malloc + calloc + realloc calls since reset */
static long n_free;   /* free(non-NULL) calls since reset */

void alloc_count_reset(void) { n_alloc = 0; n_free = 0; }
long alloc_count(void) { return n_alloc; }
long alloc_count_frees(void) { return n_free; }

void *__wrap_malloc(size_t size) { n_alloc++; return __real_malloc(size); }
void *__wrap_calloc(size_t nmemb, size_t size) { n_alloc++; return __real_calloc(nmemb, size); }
void *__wrap_realloc(void *ptr, size_t size) { n_alloc++; return __real_realloc(ptr, size); }
void __wrap_free(void *ptr)
{
    if (ptr)
        n_free++;
    __real_free(ptr);
}
