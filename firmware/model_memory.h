/* The static memory the images place their model in (dose_model_init_in): no heap for the
 * library's objects. dose_model_size() is 10,344 bytes on both Cortex-M targets (9,288
 * before 1.2's recorder kept its envelope and a suspended run in the model, and the tabulated
 * laws their pointers); the images check it against this at run time. */
#ifndef FIRMWARE_MODEL_MEMORY_H
#define FIRMWARE_MODEL_MEMORY_H

#define FIRMWARE_MODEL_BYTES 10752

typedef union firmware_model_memory {
    double align;
    unsigned char bytes[FIRMWARE_MODEL_BYTES];
} firmware_model_memory_t;

#endif
