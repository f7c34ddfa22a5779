# Cortex-M images of the library, run under QEMU (docs/firmware.md). Included by the Makefile.
#
#   make firmware         build the test and tick images for every target and the size report
#   make check-firmware   run the test images (the cycle check, the SIL example on the M7)
#   make bench-firmware   run the tick images under -icount: instructions per dose_step tick
#
# The library's sources are the Makefile's LIB_SRCS (its wildcard over src/), so that a new
# source file joins the images by itself. Each target gets its own libdose.a, linked with
# --gc-sections as an MCU project would.

ARM_CC ?= arm-none-eabi-gcc
ARM_AR ?= arm-none-eabi-ar
ARM_SIZE ?= arm-none-eabi-size
QEMU_ARM ?= qemu-system-arm
# Every instruction advances QEMU's virtual clock by 2^shift ns (firmware/insn_counter.h).
ICOUNT_SHIFT := 7

FW_TARGETS := m7 m4 m7nm
FW_CPU_m7 := -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard
FW_MACHINE_m7 := mps2-an500
FW_NAME_m7 := Cortex-M7 FPv5-D16 (double in hardware), QEMU mps2-an500
FW_CPU_m4 := -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard
FW_MACHINE_m4 := mps2-an386
FW_NAME_m4 := Cortex-M4F FPv4-SP-D16 (double in software), QEMU mps2-an386
# The M7 again with the library built with DOSE_NO_MALLOC: what the image no longer links.
FW_CPU_m7nm := $(FW_CPU_m7)
FW_MACHINE_m7nm := $(FW_MACHINE_m7)
FW_NAME_m7nm := Cortex-M7 FPv5-D16, library built with DOSE_NO_MALLOC, QEMU mps2-an500
FW_LIB_DEFS_m7nm := -DDOSE_NO_MALLOC

FW_DIR := $(BUILD)/firmware
HAVE_ARM_CC := $(shell command -v $(ARM_CC) >/dev/null 2>&1 && echo 1)
HAVE_QEMU_ARM := $(shell command -v $(QEMU_ARM) >/dev/null 2>&1 && echo 1)

# The library's own flags and warnings; -fstack-usage writes each function's frame (.su files).
FW_CFLAGS := -std=c99 $(WARNINGS) -O2 -g -mthumb -ffunction-sections -fdata-sections -fstack-usage -Iinclude
FW_LDFLAGS := -nostartfiles -T firmware/cortex-m.ld -Wl,--gc-sections
FW_COMMON := startup semihost stack print newlib_glue
SIL_SRCS := $(sort $(filter-out examples/sil/sil_host.c,$(wildcard examples/sil/*.c)))
SIL_HDRS := $(wildcard examples/sil/*.h)
# The controller example runs in the M7's test image (and on the host).
FW_SIL_TARGETS := $(if $(SIL_SRCS),m7)

.PHONY: firmware check-firmware bench-firmware

ifeq ($(HAVE_ARM_CC),1)
firmware: $(foreach t,$(FW_TARGETS),$(FW_DIR)/$(t)/test.elf $(FW_DIR)/$(t)/tick.elf) $(FW_DIR)/sizes.txt
else
firmware:
	@echo "firmware: skipped, $(ARM_CC) is not installed (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi)"
endif

# The host's figures for the images to compare with, as a header (firmware/host_reference.c).
$(FW_DIR)/host_reference: firmware/host_reference.c firmware/cycle_figures.c firmware/cycle_figures.h $(STATIC)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Ifirmware $(LDFLAGS) -o $@ firmware/host_reference.c firmware/cycle_figures.c $(STATIC) -lm

$(FW_DIR)/reference.h: $(FW_DIR)/host_reference
	$(FW_DIR)/host_reference $@

# fw_target(t): the rules of one target's library and images.
define fw_target
$(FW_DIR)/$(1)/lib/%.o: src/%.c $(LIB_HDRS) Makefile firmware/firmware.mk
	@mkdir -p $$(dir $$@)
	$(ARM_CC) $(FW_CPU_$(1)) $(FW_CFLAGS) $(FW_LIB_DEFS_$(1)) -Isrc -c $$< -o $$@

$(FW_DIR)/$(1)/libdose.a: $(patsubst src/%.c,$(FW_DIR)/$(1)/lib/%.o,$(LIB_SRCS))
	@rm -f $$@
	$(ARM_AR) rcs $$@ $$^

$(FW_DIR)/$(1)/fw/%.o: firmware/%.c $(wildcard firmware/*.h) bench/tick_load.h $(FW_DIR)/reference.h $(SIL_HDRS) firmware/firmware.mk
	@mkdir -p $$(dir $$@)
	$(ARM_CC) $(FW_CPU_$(1)) $(FW_CFLAGS) -Ifirmware -Ibench -Iexamples/sil -I$(FW_DIR) \
	    -DFIRMWARE_TARGET_NAME='"$(FW_NAME_$(1))"' -DICOUNT_SHIFT=$(ICOUNT_SHIFT) \
	    $(if $(filter $(1),$(FW_SIL_TARGETS)),-DFIRMWARE_SIL) -c $$< -o $$@

$(FW_DIR)/$(1)/sil/%.o: examples/sil/%.c $(SIL_HDRS) include/dose.h firmware/firmware.mk
	@mkdir -p $$(dir $$@)
	$(ARM_CC) $(FW_CPU_$(1)) $(FW_CFLAGS) -Iexamples/sil -c $$< -o $$@

$(FW_DIR)/$(1)/test.elf: $(foreach f,$(FW_COMMON) cycle_figures check_cycles test_main,$(FW_DIR)/$(1)/fw/$(f).o) \
        $(if $(filter $(1),$(FW_SIL_TARGETS)),$(FW_DIR)/$(1)/fw/sil_output.o $(patsubst examples/sil/%.c,$(FW_DIR)/$(1)/sil/%.o,$(SIL_SRCS))) \
        $(FW_DIR)/$(1)/libdose.a firmware/cortex-m.ld
	$(ARM_CC) $(FW_CPU_$(1)) -mthumb $(FW_LDFLAGS) -Wl,-Map=$$(@:.elf=.map) -o $$@ $$(filter %.o,$$^) $(FW_DIR)/$(1)/libdose.a -lm

$(FW_DIR)/$(1)/tick.elf: $(foreach f,$(FW_COMMON) insn_counter tick_main,$(FW_DIR)/$(1)/fw/$(f).o) \
        $(FW_DIR)/$(1)/libdose.a firmware/cortex-m.ld
	$(ARM_CC) $(FW_CPU_$(1)) -mthumb $(FW_LDFLAGS) -Wl,-Map=$$(@:.elf=.map) -o $$@ $$(filter %.o,$$^) $(FW_DIR)/$(1)/libdose.a -lm
endef
$(foreach t,$(FW_TARGETS),$(eval $(call fw_target,$(t))))

# Flash, RAM and the largest stack frames of each image, and what it took from newlib.
$(FW_DIR)/sizes.txt: $(foreach t,$(FW_TARGETS),$(FW_DIR)/$(t)/test.elf $(FW_DIR)/$(t)/tick.elf) firmware/sizes.py
	$(PYTHON) firmware/sizes.py $(FW_DIR) $(FW_TARGETS) > $@.tmp && mv $@.tmp $@
	@cat $@

# fw_run(t, image, extra qemu options): one image under QEMU, its status the image's.
fw_run = timeout 900 $(QEMU_ARM) -M $(FW_MACHINE_$(1)) -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native $(3) -kernel $(FW_DIR)/$(1)/$(2).elf

check-firmware:
ifeq ($(HAVE_ARM_CC)$(HAVE_QEMU_ARM),11)
	@$(MAKE) --no-print-directory firmware
	@failed=0; $(foreach t,$(FW_TARGETS),echo "== $(FW_DIR)/$(t)/test.elf on $(FW_MACHINE_$(t))"; \
	    $(call fw_run,$(t),test,) || failed=$$((failed + 1));) \
	if [ $$failed -ne 0 ]; then echo "$$failed firmware image(s) failed"; exit 1; fi
else
	@echo "check-firmware: skipped, needs $(ARM_CC) (gcc-arm-none-eabi, libnewlib-arm-none-eabi) and $(QEMU_ARM) (qemu-system-arm)"
endif

bench-firmware:
ifeq ($(HAVE_ARM_CC)$(HAVE_QEMU_ARM),11)
	@$(MAKE) --no-print-directory firmware
	@$(foreach t,$(FW_TARGETS),echo "== $(FW_DIR)/$(t)/tick.elf on $(FW_MACHINE_$(t)), -icount shift=$(ICOUNT_SHIFT)" && \
	    $(call fw_run,$(t),tick,-icount shift=$(ICOUNT_SHIFT)) &&) true
else
	@echo "bench-firmware: skipped, needs $(ARM_CC) and $(QEMU_ARM)"
endif
