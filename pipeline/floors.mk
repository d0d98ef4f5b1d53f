# `make floors`, `make bundle`, `make deploy` (included by the top-level Makefile).
# docs/campus.md (the data and make floors) and docs/deployment.md (bundle and deploy).
#
# make floors                      build the tools, then every module of $(BUILDING) into
#                                  $(FLOORS_DIR)/NN/: grid -> polygons -> rays, then a summary
# make floors MODULES="3 4"        only those modules
# make floors RAYS_ENCODING=uint8  the compact table (half the size; ranges up to 255 cells)
# make -j2 floors                  modules in parallel
# make bundle                      dist/floorcast-bundle-$(VERSION).tar (+ the unpacked directory)
# make deploy ROBOT=user@host:/path   rsync over ssh (or ROBOT=/some/dir), verified on arrival
# make deploy ROBOT=user@host        the Debian way: make package too, install floorcast-runtime
#                                    on the robot, the bundle into /var/lib/floorcast/bundles,
#                                    restart floorcast.service (ROBOT_ROOT=DIR: into a root prefix)
#
# A module rebuilds only when its sources, its parameters (its building.yaml entry with the
# building-wide values and its portals: $(FLOORS_DIR)/NN/module.params, rewritten only when they
# change) or the tool binaries (their SHA-256: $(FLOORS_DIR)/*.stamp) changed. A failing module
# is named with its cause, the others are still built (make -k), and the summary marks it; the
# exit status is then non-zero.

BUILD          ?= build
FLOORS_DIR     ?= $(BUILD)/floors
BUILDING       ?= data/building.yaml
MAP_TOOLS      ?= $(BUILD)/map-tools/map-tools
RAYCAST_GEN    ?= $(BUILD)/raycast-gen/raycast-gen
FLOORS_TOOL    ?= $(BUILD)/tools/floors/floors-tool
RAYS_RES       ?= 5cm
RAYS_ANGLES    ?= 360
RAYS_MAX_RANGE ?= 12m
RAYS_ENCODING  ?= uint16
# compact (tiles, zstd: the campus in about a seventh of the dense bytes) or dense (mapped).
RAYS_LAYOUT    ?= compact
MODULES        ?=

FLOORS_MK      := $(lastword $(MAKEFILE_LIST))
FLOORS_STEP    := scripts/floors-step.sh
FLOORS_MAKE     = $(MAKE) --no-print-directory -f $(FLOORS_MK) BUILD=$(BUILD)

VERSION        ?= $(shell sed -n 's/^project.floorcast VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
DIST           ?= dist
# runtime/app builds the `floorcast` command (the MCL engineer's component).
RUNTIME_BIN    ?= $(firstword $(wildcard $(BUILD)/runtime/app/floorcast $(BUILD)/runtime/floorcast) $(BUILD)/runtime/app/floorcast)
# The runtime's configuration: runtime/config when the runtime ships one, else the runtime's own
# effective defaults, printed by it into the bundle (config/mcl.yaml).
RUNTIME_CONFIG ?= $(if $(wildcard runtime/config),runtime/config,runtime-defaults)
SOUNDS         ?= data/sounds
BUNDLE_TAR     ?= 1   # 0: only the unpacked directory (what deploy copies), no tar beside it
ROBOT          ?=
ROBOT_ROOT     ?=
# A bare host (no path, not a local directory) or a root prefix: the packages travel with the
# bundle.
DEPLOY_PACKAGES = $(if $(ROBOT_ROOT),1,$(if $(ROBOT),$(if $(findstring :,$(ROBOT))$(findstring /,$(ROBOT))$(wildcard $(ROBOT)),,1)))
DEPLOY_DEBS    ?= $(if $(DEPLOY_PACKAGES),$(DIST)/floorcast-runtime_$(VERSION)_$(shell dpkg --print-architecture).deb)

.PHONY: floors floors-run floors-modules bundle bundle-run deploy deploy-run FORCE

# The README's main command: tools first (and the Debian packages they need), then the modules.
floors: build
	+@$(FLOORS_MAKE) floors-run

# Everything after the tools are built; the tests call this with their own BUILDING/FLOORS_DIR.
floors-run:
	@for t in $(MAP_TOOLS) $(RAYCAST_GEN) $(FLOORS_TOOL); do \
	  [ -x "$$t" ] || { echo "floors: $$t is missing: the build did not make it (is its component in this checkout? see make build)" >&2; exit 1; }; \
	done
	@mkdir -p $(FLOORS_DIR) && touch $(FLOORS_DIR)/.run-start && rm -f $(FLOORS_DIR)/.selected
	+@status=0; $(FLOORS_MAKE) -k floors-modules || status=$$?; \
	  scripts/floors-summary.sh $(FLOORS_DIR) $$(cat $(FLOORS_DIR)/.selected 2>/dev/null); \
	  if [ $$status -ne 0 ] && [ -f $(FLOORS_DIR)/.selected ]; then echo "floors: some modules failed (see above); the others are built" >&2; \
	  elif [ $$status -ne 0 ]; then echo "floors: nothing built (the module list from $(BUILDING) failed, see above)" >&2; fi; \
	  exit $$status

# ---- the per-module rules (read only by the inner make) -------------------------------------
ifneq ($(filter floors-modules,$(MAKECMDGOALS)),)

# Module list and sources, from building.yaml (floors-tool parses it with floorcast::manifest).
$(FLOORS_DIR)/.plan.mk: $(BUILDING) $(FLOORS_TOOL)
	@mkdir -p $(@D)
	@$(FLOORS_TOOL) plan --building $(BUILDING) --out $(FLOORS_DIR)
include $(FLOORS_DIR)/.plan.mk

# Until .plan.mk exists (a fresh build directory) make builds it and restarts: judge MODULES then.
FLOORS_SELECTED := $(if $(strip $(MODULES)),$(foreach m,$(MODULES),$(or $(FLOORS_NN_$(m)),$(if $(wildcard $(FLOORS_DIR)/.plan.mk),$(error floors: module '$(m)' is not in $(BUILDING) (it has $(FLOORS_ALL)))))),$(FLOORS_ALL))

# Ray-table options: a stamp rewritten only when they change, so changing them rebuilds the tables.
$(FLOORS_DIR)/rays.params: FORCE
	@mkdir -p $(@D)
	@printf 'res %s\nangles %s\nmax_range %s\nencoding %s\nlayout %s\n' '$(RAYS_RES)' '$(RAYS_ANGLES)' \
	  '$(RAYS_MAX_RANGE)' '$(RAYS_ENCODING)' '$(RAYS_LAYOUT)' > $@.new
	@if cmp -s $@.new $@; then rm -f $@.new; else mv -f $@.new $@; fi

# The tools' identity: their SHA-256, rewritten only when it changes, so relinking a tool into the
# same bytes rebuilds nothing while a changed tool rebuilds every module.
$(FLOORS_DIR)/map-tools.stamp $(FLOORS_DIR)/raycast-gen.stamp: FORCE
	@mkdir -p $(@D)
	@sha256sum $(if $(findstring map-tools.stamp,$@),$(MAP_TOOLS),$(RAYCAST_GEN)) | cut -d' ' -f1 > $@.new
	@if cmp -s $@.new $@; then rm -f $@.new; else mv -f $@.new $@; fi

# Stamps are written by `floors-tool plan` (only when they change); recreated if deleted.
$(FLOORS_DIR)/%/module.params: $(FLOORS_DIR)/.plan.mk
	@[ -f $@ ] || $(FLOORS_TOOL) plan --building $(BUILDING) --out $(FLOORS_DIR)

define FLOORS_MODULE_RULES
$(FLOORS_DIR)/$(1)/grid.h5: $(FLOORS_PLAN_$(1)) $(FLOORS_BOUNDARY_$(1)) $(FLOORS_DIR)/$(1)/module.params $(FLOORS_DIR)/map-tools.stamp
	@$(FLOORS_STEP) $(FLOORS_DIR)/$(1) $(1) grid -- \
	  $(MAP_TOOLS) grid --building $(BUILDING) --module $(FLOORS_ID_$(1)) --out $(FLOORS_DIR)/$(1)

$(FLOORS_DIR)/$(1)/navmesh.h5: $(FLOORS_WALLS_$(1)) $(FLOORS_BOUNDARY_$(1)) $(FLOORS_DIR)/$(1)/module.params $(FLOORS_DIR)/$(1)/grid.h5 $(FLOORS_DIR)/map-tools.stamp
	@$(FLOORS_STEP) $(FLOORS_DIR)/$(1) $(1) polygons -- \
	  $(MAP_TOOLS) polygons --building $(BUILDING) --module $(FLOORS_ID_$(1)) --out $(FLOORS_DIR)/$(1)

$(FLOORS_DIR)/$(1)/rays.h5: $(FLOORS_DIR)/$(1)/grid.h5 $(FLOORS_DIR)/rays.params $(FLOORS_DIR)/raycast-gen.stamp
	@$(FLOORS_STEP) $(FLOORS_DIR)/$(1) $(1) rays -- \
	  $(RAYCAST_GEN) --grid $(FLOORS_DIR)/$(1)/grid.h5 --res $(RAYS_RES) --angles $(RAYS_ANGLES) \
	  --max-range $(RAYS_MAX_RANGE) --encoding $(RAYS_ENCODING) --layout $(RAYS_LAYOUT) \
	  --out $(FLOORS_DIR)/$(1)/rays.h5

$(FLOORS_DIR)/$(1)/stats.txt: $(FLOORS_DIR)/$(1)/grid.h5 $(if $(FLOORS_WALLS_$(1)),$(FLOORS_DIR)/$(1)/navmesh.h5) $(FLOORS_DIR)/$(1)/rays.h5 $(FLOORS_TOOL)
	@$(FLOORS_STEP) $(FLOORS_DIR)/$(1) $(1) stats --output $$@ -- $(FLOORS_TOOL) stats --dir $(FLOORS_DIR)/$(1)

floors-modules: $(FLOORS_DIR)/$(1)/stats.txt
endef
$(foreach nn,$(FLOORS_SELECTED),$(eval $(call FLOORS_MODULE_RULES,$(nn))))

floors-modules: | $(FLOORS_DIR)/.selected-written
# Written only once the plan is current (with -k a failed plan would otherwise leave a stale list).
$(FLOORS_DIR)/.selected-written: $(FLOORS_DIR)/.plan.mk FORCE
	@echo '$(FLOORS_SELECTED)' > $(FLOORS_DIR)/.selected

endif

FORCE:

# ---- bundle and deploy (docs/deployment.md) --------------------------------------------------
bundle: floors
	+@$(FLOORS_MAKE) bundle-run

bundle-run:
	@scripts/bundle.sh --floors $(FLOORS_DIR) --building $(BUILDING) --runtime $(RUNTIME_BIN) \
	  --config $(RUNTIME_CONFIG) --sounds $(SOUNDS) --version $(VERSION) --out $(DIST) \
	  $(if $(filter 0,$(strip $(BUNDLE_TAR))),--no-tar)

deploy: bundle $(if $(DEPLOY_PACKAGES),package)
	+@$(FLOORS_MAKE) deploy-run

deploy-run:
	@[ -n "$(ROBOT)$(ROBOT_ROOT)" ] || { echo "deploy: set ROBOT=user@host:/path or a local directory (the bundle), ROBOT=user@host (packages, bundle and service) or ROBOT_ROOT=DIR (the same into a root prefix)" >&2; exit 1; }
	@scripts/deploy.sh $(foreach d,$(DEPLOY_DEBS),--package $(d)) $(DIST)/floorcast-bundle-$(VERSION) '$(or $(ROBOT_ROOT),$(ROBOT))'
