# Tools around the pipeline: the campus generator, and the end-to-end tests of `make floors`,
# `make bundle` and `make deploy` (tests/pipeline/).
add_subdirectory(campus-gen)
