// A process that links quatvk's glTF importer and libassimp: Debian's libdraco, which libassimp
// links, exports its own copy of tinygltf, of another layout. Where it comes before libtinygltf
// on the link line, the glTF importer's calls bind to it and corrupt memory (seen under ASan:
// ~TinyGLTF freeing a stack address). quatvk::assimp puts libtinygltf first; this checks that the
// symbol the importer calls is libtinygltf's in this program, which links as a user's would.
#include <quatvk/assimp.hpp>
#include <quatvk/gltf.hpp>

#include <catch2/catch.hpp>

#include <dlfcn.h>

#include <string>

TEST_CASE("in a program with the assimp importer, the glTF importer's tinygltf is libtinygltf's", "[assimp][link]") {
    // tinygltf::TinyGLTF::LoadBinaryFromFile(Model*, std::string*, std::string*, const std::string&, unsigned),
    // which src/import/tinygltf_reader.cpp calls: the first definition in the global lookup order
    // is the one the program's calls bind to.
    const char* symbol =
        "_ZN8tinygltf8TinyGLTF18LoadBinaryFromFileEPNS_5ModelEPNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEES9_RKS8_j";
    void* address = dlsym(RTLD_DEFAULT, symbol);
    REQUIRE(address != nullptr);
    Dl_info info{};
    REQUIRE(dladdr(address, &info) != 0);
    REQUIRE(info.dli_fname != nullptr);
    const std::string library = info.dli_fname;
    INFO("tinygltf::TinyGLTF::LoadBinaryFromFile resolves into " << library);
    CHECK(library.find("libtinygltf") != std::string::npos);
    // And the libraries are really both here: the importer's entry point is linked.
    CHECK(&quatvk::assimp::load != nullptr);
}
