// xdmf_read FILE.xmf: what a reader built on the XDMF 3 library sees in a temporal collection of
// unstructured grids (ParaView's Xdmf3 readers are built on this library): per grid its name,
// time, points, cells and topology, the sum of the point coordinates, and per attribute its centre,
// number of values, number type and sum. tests/cli/particle_xdmf_library.sh compares this with the
// .h5 read through h5py. Exit 1 with a message where the library cannot read the file.
#include <XdmfAttribute.hpp>
#include <XdmfAttributeCenter.hpp>
#include <XdmfArrayType.hpp>
#include <XdmfDomain.hpp>
#include <XdmfGeometry.hpp>
#include <XdmfGridCollection.hpp>
#include <XdmfReader.hpp>
#include <XdmfTime.hpp>
#include <XdmfTopology.hpp>
#include <XdmfTopologyType.hpp>
#include <XdmfUnstructuredGrid.hpp>

#include <cstdio>
#include <exception>

namespace {
double sum(XdmfArray& a) {
  double s = 0.0;
  for (unsigned i = 0; i < a.getSize(); ++i) s += a.getValue<double>(i);
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: xdmf_read FILE.xmf\n");
    return 2;
  }
  try {
    auto domain = shared_dynamic_cast<XdmfDomain>(XdmfReader::New()->read(argv[1]));
    if (!domain || domain->getNumberGridCollections() != 1) {
      std::fprintf(stderr, "%s: no single grid collection\n", argv[1]);
      return 1;
    }
    auto collection = domain->getGridCollection(0);
    std::printf("collection %s %s grids %u\n", collection->getName().c_str(),
                collection->getType() == XdmfGridCollectionType::Temporal() ? "temporal" : "other",
                collection->getNumberUnstructuredGrids());
    for (unsigned g = 0; g < collection->getNumberUnstructuredGrids(); ++g) {
      auto grid = collection->getUnstructuredGrid(g);
      auto geometry = grid->getGeometry();
      auto topology = grid->getTopology();
      geometry->read();
      topology->read();
      std::printf("grid %s time %.17g points %u cells %u topology %s geometry_sum %.17g\n", grid->getName().c_str(),
                  grid->getTime() ? grid->getTime()->getValue() : -1.0, geometry->getNumberPoints(),
                  topology->getNumberElements(), topology->getType()->getName().c_str(), sum(*geometry));
      for (unsigned a = 0; a < grid->getNumberAttributes(); ++a) {
        auto attribute = grid->getAttribute(a);
        attribute->read();
        const bool node = attribute->getCenter() == XdmfAttributeCenter::Node();
        std::printf("attribute %s %s %u %s %.17g\n", attribute->getName().c_str(), node ? "Node" : "other",
                    attribute->getSize(),
                    attribute->getArrayType()->getName().c_str(), sum(*attribute));
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
    return 1;
  }
  return 0;
}
