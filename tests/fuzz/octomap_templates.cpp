// OctoMap's tree templates, instantiated here without comparison tracing
// and linked before every other object of a harness (tests/fuzz/run): the
// linker keeps the first copy of a template function, and without this one
// it kept lib/src/io/octomap_io.cpp's, which is traced because it parses
// files. The fuzz_afmd_scan harness spent 13 % of its time tracing the
// comparisons of OctoMap's ray insertion (updateNodeRecurs), which say
// nothing about the input (perf, issue #21).
#include <octomap/OcTree.h>

template class octomap::OcTreeBaseImpl<octomap::OcTreeNode, octomap::AbstractOccupancyOcTree>;
template class octomap::OccupancyOcTreeBase<octomap::OcTreeNode>;
