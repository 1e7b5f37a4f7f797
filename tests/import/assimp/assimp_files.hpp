// Test helper: small model files, written at test time, for the assimp importer's tests. They
// cover what the models of assimp-testmodels (/usr/share/assimp/models) lack: a skinned and
// animated ASCII FBX with pivots and a Z-up axis system, a COLLADA skin with many influences per
// vertex, an animated SMD, BVH files with chosen frame values, and a truncated binary FBX.
// Every function writes one file into `dir` (which must exist) and returns its path.
// What assimp 5.2.5 (Debian 5.2.5~ds0) makes of each file, read with
// Importer::ReadFile(path, aiProcess_Triangulate), is written beside its generator.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace quatvk::test::assimp_files {

namespace detail {

inline std::filesystem::path write(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + path.string());
    return path;
}

// Numbers separated by `sep`, 9 significant digits (what a float holds).
inline std::string join(const std::vector<double>& values, const char* sep = " ") {
    std::ostringstream s;
    s.precision(9);
    for (std::size_t i = 0; i < values.size(); ++i) s << (i ? sep : "") << values[i];
    return s.str();
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// ASCII FBX 7.4: a leg. Z up (UpAxis=2, FrontAxis=1 with sign -1, CoordAxis=0), centimetres
// (UnitScaleFactor=1), 30 fps (TimeMode=6).
//  * Skeleton: LimbNode models Hip > Knee > Ankle under the root; Hip at (0,0,100), Knee and
//    Ankle each 50 lower. Knee has PreRotation (0,0,30) and RotationPivot (0,0,5): the pivot lies
//    on the pre-rotation's axis, so the bind pose stays simple (worlds Hip = T(0,0,100),
//    Knee = T(0,0,50)·Rz(30°), Ankle = Rz(30°): the clusters' TransformLink and the BindPose),
//    while Knee's animated X/Y rotation does turn about the pivot.
//  * Mesh "Leg" (identity transform): a 10x10 box from z=0 to z=100 in two segments,
//    12 control points (rings of 4 at z=100, 50, 0), 10 quads. Weights: top ring Hip 1; middle
//    ring Hip .25, Knee .5, Ankle .25; bottom ring Knee .4, Ankle .6.
//  * Stack "Walk" (0..2 s), one layer, keys at 0, 1, 2 s (46186158000 FBX ticks a second):
//    Knee "Lcl Rotation" X 0,30,60 / Y 0,10,0 / Z 0,0,0 degrees; Hip "Lcl Translation"
//    X 0,0,0 / Y 0,10,0 / Z 100,100,100.
// assimp 5.2.5 reads (AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS at its default, true):
//  * nodes RootNode > Hip > Knee_$AssimpFbx$_Translation > _RotationPivot > _PreRotation >
//    _Rotation > _RotationPivotInverse > Knee > Ankle, and RootNode > Leg (with the mesh);
//  * mesh "Leg": 40 vertices (one per polygon corner), 20 triangles, 3 bones (Hip, Knee, Ankle,
//    28 weights each), max 3 influences, weights sum to 1; aiBone::mOffsetMatrix = the cluster's
//    Transform, so bone node world · offset = identity; a default material (logged as an error);
//  * animation "Walk": 30 ticks/s, duration 60; channels "Hip" (3 position, 3 rotation,
//    3 scaling keys) and "Knee_$AssimpFbx$_Rotation" (1 position, 3 rotation, 1 scaling key),
//    pre/post state aiAnimBehaviour_DEFAULT;
//  * metadata (int32) UpAxis=2, UpAxisSign=1, FrontAxis=1, FrontAxisSign=-1, CoordAxis=0,
//    CoordAxisSign=1, FrameRate=6; (float) UnitScaleFactor=1; (uint64) TimeSpanStop=0 (sic);
//    SourceAsset_FormatVersion "7400". assimp does not turn Z up into Y up nor scale
//    centimetres: the importer must apply that metadata.
// Truncated anywhere (e.g. text.substr(0, n)), the text fails with "FBX-Parser ... unexpected
// end of file ...".
inline std::string ascii_fbx_skinned_text() {
    std::ostringstream x;
    // `name: *count { a: values }`, FBX's ASCII array; count = number of comma-separated values.
    auto array = [&](const char* tabs, const char* name, const std::string& values) {
        x << tabs << name << ": *" << std::count(values.begin(), values.end(), ',') + 1 << " {\n"
          << tabs << "\ta: " << values << "\n" << tabs << "}\n";
    };
    // Matrices as FBX stores them: column-major, translation in elements 12..14.
    const std::string rz30 = "0.8660254037844387,0.5,0,0,-0.5,0.8660254037844387,0,0,0,0,1,0,";
    const std::string rz_30 = "0.8660254037844387,-0.5,0,0,0.5,0.8660254037844387,0,0,0,0,1,0,";
    const std::string identity = "1,0,0,0,0,1,0,0,0,0,1,0,";
    // Object ids: bone models 1000-1002 (their NodeAttribute id + 1000, Cluster id + 3001), mesh
    // model 1100, geometry 3000, skin 4000, stack 5000, layer 5001, curve nodes 5100 (Knee R)
    // and 5200 (Hip T) with their X, Y, Z curves at +1, +2, +3, bind pose 6000.
    struct Bone {
        int id;
        std::string name, properties, world, inverse_world, indexes, weights;
    };
    const Bone bones[3] = {
        {1000, "Hip", "\t\t\tP: \"Lcl Translation\", \"Lcl Translation\", \"\", \"A\",0,0,100\n",
         identity + "0,0,100,1", identity + "0,0,-100,1", "0,1,2,3,4,5,6,7", "1,1,1,1,0.25,0.25,0.25,0.25"},
        {1001, "Knee",
         "\t\t\tP: \"RotationActive\", \"bool\", \"\", \"\",1\n"
         "\t\t\tP: \"PreRotation\", \"Vector3D\", \"Vector\", \"\",0,0,30\n"
         "\t\t\tP: \"RotationPivot\", \"Vector3D\", \"Vector\", \"\",0,0,5\n"
         "\t\t\tP: \"Lcl Translation\", \"Lcl Translation\", \"\", \"A\",0,0,-50\n",
         rz30 + "0,0,50,1", rz_30 + "0,0,-50,1", "4,5,6,7,8,9,10,11", "0.5,0.5,0.5,0.5,0.4,0.4,0.4,0.4"},
        {1002, "Ankle", "\t\t\tP: \"Lcl Translation\", \"Lcl Translation\", \"\", \"A\",0,0,-50\n",
         rz30 + "0,0,0,1", rz_30 + "0,0,0,1", "4,5,6,7,8,9,10,11", "0.25,0.25,0.25,0.25,0.6,0.6,0.6,0.6"},
    };

    x << R"(; FBX 7.4.0 project file
; Written by quatvk's tests: a skinned, animated leg.
; ----------------------------------------------------

FBXHeaderExtension:  {
	FBXHeaderVersion: 1003
	FBXVersion: 7400
	Creator: "quatvk tests"
}
GlobalSettings:  {
	Version: 1000
	Properties70:  {
		P: "UpAxis", "int", "Integer", "",2
		P: "UpAxisSign", "int", "Integer", "",1
		P: "FrontAxis", "int", "Integer", "",1
		P: "FrontAxisSign", "int", "Integer", "",-1
		P: "CoordAxis", "int", "Integer", "",0
		P: "CoordAxisSign", "int", "Integer", "",1
		P: "OriginalUpAxis", "int", "Integer", "",2
		P: "OriginalUpAxisSign", "int", "Integer", "",1
		P: "UnitScaleFactor", "double", "Number", "",1
		P: "OriginalUnitScaleFactor", "double", "Number", "",1
		P: "TimeMode", "enum", "", "",6
		P: "TimeSpanStart", "KTime", "Time", "",0
		P: "TimeSpanStop", "KTime", "Time", "",92372316000
		P: "CustomFrameRate", "double", "Number", "",-1
	}
}
Documents:  {
	Count: 1
	Document: 1, "", "Scene" {
		Properties70:  {
			P: "ActiveAnimStackName", "KString", "", "", "Walk"
		}
		RootNode: 0
	}
}
References:  {
}
Definitions:  {
	Version: 100
)";
    const std::pair<const char*, int> object_types[] = {
        {"GlobalSettings", 1}, {"NodeAttribute", 3},  {"Model", 4},          {"Geometry", 1},
        {"Deformer", 4},       {"Pose", 1},           {"AnimationStack", 1}, {"AnimationLayer", 1},
        {"AnimationCurveNode", 2}, {"AnimationCurve", 6}};
    int object_count = 0;
    for (const auto& type : object_types) object_count += type.second;
    x << "\tCount: " << object_count << "\n";
    for (const auto& [type, count] : object_types)
        x << "\tObjectType: \"" << type << "\" {\n\t\tCount: " << count << "\n\t}\n";
    x << "}\nObjects:  {\n";
    for (const Bone& b : bones) {
        x << "\tNodeAttribute: " << b.id + 1000 << ", \"NodeAttribute::\", \"LimbNode\" {\n"
          << "\t\tTypeFlags: \"Skeleton\"\n\t}\n";
        x << "\tModel: " << b.id << ", \"Model::" << b.name << "\", \"LimbNode\" {\n\t\tVersion: 232\n"
          << "\t\tProperties70:  {\n" << b.properties << "\t\t}\n\t\tShading: Y\n\t\tCulling: \"CullingOff\"\n\t}\n";
    }
    x << "\tModel: 1100, \"Model::Leg\", \"Mesh\" {\n\t\tVersion: 232\n\t\tProperties70:  {\n\t\t}\n"
      << "\t\tShading: Y\n\t\tCulling: \"CullingOff\"\n\t}\n";
    x << "\tGeometry: 3000, \"Geometry::Leg\", \"Mesh\" {\n";
    array("\t\t", "Vertices", "-5,-5,100,5,-5,100,5,5,100,-5,5,100,-5,-5,50,5,-5,50,5,5,50,-5,5,50,"
                              "-5,-5,0,5,-5,0,5,5,0,-5,5,0");
    array("\t\t", "PolygonVertexIndex", "0,4,5,-2,1,5,6,-3,2,6,7,-4,3,7,4,-1,4,8,9,-6,5,9,10,-7,6,10,11,-8,"
                                        "7,11,8,-5,0,1,2,-4,8,11,10,-10");
    x << "\t\tGeometryVersion: 124\n\t}\n"
      << "\tDeformer: 4000, \"Deformer::Skin\", \"Skin\" {\n\t\tVersion: 101\n\t\tLink_DeformAcuracy: 50\n\t}\n";
    // Cluster: Transform = inverse(bone's world at bind) · mesh's world (identity), which
    // assimp 5.2.5 takes as aiBone::mOffsetMatrix; TransformLink = bone's world at bind.
    for (const Bone& b : bones) {
        x << "\tDeformer: " << b.id + 3001 << ", \"SubDeformer::" << b.name << "\", \"Cluster\" {\n"
          << "\t\tVersion: 100\n\t\tUserData: \"\", \"\"\n";
        array("\t\t", "Indexes", b.indexes);
        array("\t\t", "Weights", b.weights);
        array("\t\t", "Transform", b.inverse_world);
        array("\t\t", "TransformLink", b.world);
        x << "\t}\n";
    }
    x << "\tPose: 6000, \"Pose::BindPose\", \"BindPose\" {\n\t\tType: \"BindPose\"\n\t\tVersion: 100\n"
      << "\t\tNbPoseNodes: 4\n\t\tPoseNode:  {\n\t\t\tNode: 1100\n";
    array("\t\t\t", "Matrix", identity + "0,0,0,1");
    x << "\t\t}\n";
    for (const Bone& b : bones) {
        x << "\t\tPoseNode:  {\n\t\t\tNode: " << b.id << "\n";
        array("\t\t\t", "Matrix", b.world);
        x << "\t\t}\n";
    }
    x << R"(	}
	AnimationStack: 5000, "AnimStack::Walk", "" {
		Properties70:  {
			P: "LocalStart", "KTime", "Time", "",0
			P: "LocalStop", "KTime", "Time", "",92372316000
			P: "ReferenceStart", "KTime", "Time", "",0
			P: "ReferenceStop", "KTime", "Time", "",92372316000
		}
	}
	AnimationLayer: 5001, "AnimLayer::BaseLayer", "" {
	}
)";
    for (auto [id, name, z] : {std::tuple{5100, "R", 0}, {5200, "T", 100}})
        x << "\tAnimationCurveNode: " << id << ", \"AnimCurveNode::" << name << "\", \"\" {\n\t\tProperties70:  {\n"
          << "\t\t\tP: \"d|X\", \"Number\", \"\", \"A\",0\n\t\t\tP: \"d|Y\", \"Number\", \"\", \"A\",0\n"
          << "\t\t\tP: \"d|Z\", \"Number\", \"\", \"A\"," << z << "\n\t\t}\n\t}\n";
    // Curves 510x: Knee's rotation X, Y, Z (degrees); 520x: Hip's translation X, Y, Z (cm).
    for (auto [id, values] : {std::pair{5101, "0,30,60"}, {5102, "0,10,0"}, {5103, "0,0,0"},
                              {5201, "0,0,0"}, {5202, "0,10,0"}, {5203, "100,100,100"}}) {
        x << "\tAnimationCurve: " << id << ", \"AnimCurve::\", \"\" {\n\t\tDefault: "
          << std::string(values).substr(0, std::string(values).find(',')) << "\n\t\tKeyVer: 4008\n";
        array("\t\t", "KeyTime", "0,46186158000,92372316000");
        array("\t\t", "KeyValueFloat", values);
        array("\t\t", "KeyAttrFlags", "24836");  // linear
        array("\t\t", "KeyAttrDataFloat", "0,0,0,0");
        array("\t\t", "KeyAttrRefCount", "3");
        x << "\t}\n";
    }
    // Connections: child -> parent ("OO"), or curve node -> property ("OP").
    x << "}\nConnections:  {\n";
    for (const Bone& b : bones)  // model -> parent, attribute -> model, cluster -> skin, model -> cluster
        x << "\tC: \"OO\"," << b.id << ',' << (b.id == 1000 ? 0 : b.id - 1) << "\n\tC: \"OO\"," << b.id + 1000
          << ',' << b.id << "\n\tC: \"OO\"," << b.id + 3001 << ",4000\n\tC: \"OO\"," << b.id << ',' << b.id + 3001
          << '\n';
    x << R"(	C: "OO",1100,0
	C: "OO",3000,1100
	C: "OO",4000,3000
	C: "OO",5001,5000
	C: "OO",5100,5001
	C: "OO",5200,5001
	C: "OP",5100,1001, "Lcl Rotation"
	C: "OP",5200,1000, "Lcl Translation"
)";
    for (int node : {5100, 5200})
        for (int axis = 0; axis < 3; ++axis)
            x << "\tC: \"OP\"," << node + 1 + axis << ',' << node << ", \"d|" << "XYZ"[axis] << "\"\n";
    x << "}\nTakes:  {\n\tCurrent: \"Walk\"\n}\n";
    return x.str();
}

inline std::filesystem::path ascii_fbx_skinned(const std::filesystem::path& dir) {
    return detail::write(dir / "leg_skinned_ascii.fbx", ascii_fbx_skinned_text());
}

// ---------------------------------------------------------------------------------------------
// COLLADA 1.4.1, Y up, metres: a strip of quads along +Y (levels y = 0..n, two vertices each,
// 2(n+1) vertices, 2n triangles) skinned to a chain of n = max(3, influences) joints
// Joint0..Joint{n-1} (<node type="JOINT">, id = sid = name), each 1 above its parent.
//  * Vertex 0 has `influences` (m) influences: Joint0..Joint{m-1}, weights k/(1+..+m) for
//    k = 1..m (distinct, summing to 1). Other vertices: levels 0 and n one joint (weight 1),
//    level k Joint{k} .7 and Joint{k-1} .3.
//  * Inverse bind matrices translate(0,-k,0); bind_shape_matrix identity.
//  * Animation (keys at 0, .5, 1 s, LINEAR): Joint1's <rotate sid="rotateZ"> ANGLE 0, 20, 45
//    degrees, and Joint2's <matrix sid="transform"> = translate(0,1,0)·rotateX(0, 25, 50°).
// assimp 5.2.5 reads, for influences = 10: nodes "scene" > Joint0 > ... > Joint9, and
// scene > "strip" (with the mesh); mesh "strip-mesh": 60 vertices (3 per triangle), 20 faces,
// 10 bones, max 10 influences (4 with aiProcess_LimitBoneWeights), bone node world · offset =
// identity; one animation "animation", 1000 ticks/s, duration 1000, channels Joint1 and Joint2
// with 3 position, rotation and scaling keys each, pre/post state DEFAULT; metadata only
// SourceAsset_* (assimp itself folds <up_axis> and <unit> into the root node's transform).
namespace detail {

inline std::string collada_text(int influences, bool with_weights_source) {
    const int m = std::max(1, influences);
    const int n = std::max(3, m);
    std::ostringstream x;
    x.precision(9);
    auto source = [&](const std::string& id, const std::string& array, const std::string& values,
                      std::size_t count, int stride, const std::string& params) {
        const std::string type = array == "Name_array" ? "Name_array" : "float_array";
        x << "      <source id=\"" << id << "\">\n        <" << type << " id=\"" << id << "-array\" count=\""
          << count * stride << "\">" << values << "</" << type << ">\n"
          << "        <technique_common><accessor source=\"#" << id << "-array\" count=\"" << count
          << "\" stride=\"" << stride << "\">" << params << "</accessor></technique_common>\n      </source>\n";
    };
    auto param = [](const char* name, const char* type) {
        return std::string("<param name=\"") + name + "\" type=\"" + type + "\"/>";
    };

    x << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <contributor><authoring_tool>quatvk tests</authoring_tool></contributor>
    <unit name="meter" meter="1"/>
    <up_axis>Y_UP</up_axis>
  </asset>
  <library_geometries>
    <geometry id="strip-mesh" name="strip">
      <mesh>
)";
    const int vertex_count = 2 * (n + 1);
    std::vector<double> positions;
    for (int k = 0; k <= n; ++k) positions.insert(positions.end(), {-0.5, double(k), 0, 0.5, double(k), 0});
    source("strip-positions", "float_array", join(positions), vertex_count, 3,
           param("X", "float") + param("Y", "float") + param("Z", "float"));
    x << "        <vertices id=\"strip-vertices\"><input semantic=\"POSITION\" source=\"#strip-positions\"/></vertices>\n"
      << "        <triangles count=\"" << 2 * n << "\">\n"
      << "          <input semantic=\"VERTEX\" source=\"#strip-vertices\" offset=\"0\"/>\n          <p>";
    for (int k = 0; k < n; ++k) {
        const int a = 2 * k;
        x << (k ? " " : "") << a << ' ' << a + 1 << ' ' << a + 3 << ' ' << a << ' ' << a + 3 << ' ' << a + 2;
    }
    x << "</p>\n        </triangles>\n      </mesh>\n    </geometry>\n  </library_geometries>\n";

    // Skin: one weight entry per (vertex, influence).
    std::vector<double> weights;
    std::ostringstream vcount, v;
    auto influence = [&](int joint, double weight) {
        v << (weights.empty() ? "" : " ") << joint << ' ' << weights.size();
        weights.push_back(weight);
    };
    const double sum = m * (m + 1) / 2.0;
    for (int vertex = 0; vertex < vertex_count; ++vertex) {
        const int k = vertex / 2;
        int count = 1;
        if (vertex == 0) {
            count = m;
            for (int j = 0; j < m; ++j) influence(j, (j + 1) / sum);
        } else if (k == 0 || k == n) {
            influence(std::min(k, n - 1), 1.0);
        } else {
            count = 2;
            influence(k, 0.7);
            influence(k - 1, 0.3);
        }
        vcount << (vertex ? " " : "") << count;
    }
    std::string joint_names, inverse_binds;
    for (int j = 0; j < n; ++j) {
        // Appended piece by piece: `"literal" + std::string` trips GCC 12's false -Wrestrict.
        joint_names += j ? " Joint" : "Joint";
        joint_names += std::to_string(j);
        inverse_binds += j ? " " : "";
        inverse_binds += join({1, 0, 0, 0, 0, 1, 0, double(-j), 0, 0, 1, 0, 0, 0, 0, 1});
    }
    x << "  <library_controllers>\n    <controller id=\"strip-skin\" name=\"skin\">\n"
      << "      <skin source=\"#strip-mesh\">\n"
      << "      <bind_shape_matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</bind_shape_matrix>\n";
    source("skin-joints", "Name_array", joint_names, n, 1, param("JOINT", "name"));
    source("skin-inverse-binds", "float_array", inverse_binds, n, 16, param("TRANSFORM", "float4x4"));
    if (with_weights_source) source("skin-weights", "float_array", join(weights), weights.size(), 1, param("WEIGHT", "float"));
    x << R"(      <joints>
        <input semantic="JOINT" source="#skin-joints"/>
        <input semantic="INV_BIND_MATRIX" source="#skin-inverse-binds"/>
      </joints>
      <vertex_weights count=")" << vertex_count << R"(">
        <input semantic="JOINT" source="#skin-joints" offset="0"/>
        <input semantic="WEIGHT" source="#skin-weights" offset="1"/>
        <vcount>)" << vcount.str() << "</vcount>\n        <v>" << v.str() << R"(</v>
      </vertex_weights>
      </skin>
    </controller>
  </library_controllers>
  <library_animations>
)";
    // One <animation> per animated element: 3 keys, LINEAR.
    auto animation = [&](const std::string& id, const std::string& target, const std::string& values,
                         int stride, const std::string& params) {
        x << "    <animation id=\"" << id << "\">\n";
        source(id + "-input", "float_array", "0 0.5 1", 3, 1, param("TIME", "float"));
        source(id + "-output", "float_array", values, 3, stride, params);
        source(id + "-interpolation", "Name_array", "LINEAR LINEAR LINEAR", 3, 1, param("INTERPOLATION", "name"));
        x << "      <sampler id=\"" << id << "-sampler\">\n"
          << "        <input semantic=\"INPUT\" source=\"#" << id << "-input\"/>\n"
          << "        <input semantic=\"OUTPUT\" source=\"#" << id << "-output\"/>\n"
          << "        <input semantic=\"INTERPOLATION\" source=\"#" << id << "-interpolation\"/>\n"
          << "      </sampler>\n      <channel source=\"#" << id << "-sampler\" target=\"" << target << "\"/>\n"
          << "    </animation>\n";
    };
    auto joint2_matrix = [](double degrees) {
        const double r = degrees * std::numbers::pi / 180, c = std::cos(r), s = std::sin(r);
        return join({1, 0, 0, 0, 0, c, -s, 1, 0, s, c, 0, 0, 0, 0, 1});
    };
    animation("joint1-rotate", "Joint1/rotateZ.ANGLE", "0 20 45", 1, param("ANGLE", "float"));
    animation("joint2-matrix", "Joint2/transform",
              joint2_matrix(0) + " " + joint2_matrix(25) + " " + joint2_matrix(50), 16, param("TRANSFORM", "float4x4"));
    x << "  </library_animations>\n  <library_visual_scenes>\n    <visual_scene id=\"scene\" name=\"scene\">\n";
    for (int j = 0; j < n; ++j) {
        const std::string name = "Joint" + std::to_string(j), indent(6 + 2 * j, ' ');
        x << indent << "<node id=\"" << name << "\" sid=\"" << name << "\" name=\"" << name << "\" type=\"JOINT\">\n";
        if (j == 2)
            x << indent << "  <matrix sid=\"transform\">" << joint2_matrix(0) << "</matrix>\n";
        else
            x << indent << "  <translate sid=\"translate\">0 " << (j ? 1 : 0) << " 0</translate>\n"
              << indent << "  <rotate sid=\"rotateZ\">0 0 1 0</rotate>\n";
    }
    for (int j = n - 1; j >= 0; --j) x << std::string(6 + 2 * j, ' ') << "</node>\n";
    x << R"(      <node id="strip" name="strip" type="NODE">
        <instance_controller url="#strip-skin">
          <skeleton>#Joint0</skeleton>
        </instance_controller>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene>
    <instance_visual_scene url="#scene"/>
  </scene>
</COLLADA>
)";
    return x.str();
}

}  // namespace detail

inline std::string collada_skinned_text(int influences) { return detail::collada_text(influences, true); }

inline std::filesystem::path collada_skinned(const std::filesystem::path& dir, int influences) {
    return detail::write(dir / ("strip_skinned_" + std::to_string(influences) + ".dae"),
                         collada_skinned_text(influences));
}

// collada_skinned(dir, 4) without the skin's weights <source>: <vertex_weights>'s
// <input semantic="WEIGHT" source="#skin-weights"> names a source that is not in the file.
// assimp 5.2.5 refuses the file: ReadFile returns null, GetErrorString() is
// 'Unable to resolve library reference "skin-weights".' (`assimp export` fails the same way).
inline std::filesystem::path collada_missing_skin_source(const std::filesystem::path& dir) {
    return detail::write(dir / "strip_missing_weights_source.dae", detail::collada_text(4, false));
}

// ---------------------------------------------------------------------------------------------
// Valve SMD (version 1): bones 0 "root" > 1 "upper" > 2 "lower" (each 10 above its parent),
// 5 skeleton frames (time 0..4) in which "upper" turns about X and "lower" about Z (radians),
// and 4 triangles (a 2x20 strip of 2 quads, texture "skin.bmp") whose vertices link to bones:
// "parent px py pz nx ny nz u v links (bone weight)*".
// assimp 5.2.5 reads: nodes "<SMD_root>" (with the mesh) > root > upper > lower; one mesh,
// 12 vertices, 4 faces, 3 bones, max 3 influences, weights sum to 1; one animation named "",
// 25 ticks/s, duration 4, channels root, upper, lower with 5 position and 5 rotation keys and
// 1 scaling key each, pre/post state DEFAULT. Only the skeleton's frames give the animation.
inline std::filesystem::path smd_animated(const std::filesystem::path& dir) {
    std::ostringstream x;
    x << "version 1\nnodes\n0 \"root\" -1\n1 \"upper\" 0\n2 \"lower\" 1\nend\nskeleton\n";
    for (int t = 0; t < 5; ++t) {
        x << "time " << t << "\n0 0 0 0 0 0 0\n"
          << "1 0 10 0 " << 0.2 * t << " 0 0\n"
          << "2 0 10 0 0 0 " << -0.15 * t << "\n";
    }
    x << "end\ntriangles\n";
    // Strip vertices (x, y, parent bone, links). assimp gives the parent bone 1 - (sum of the
    // links' weights); a link naming the parent itself is dropped ("Bone index overflow").
    // y = 0: root .8, upper .2; y = 10: upper .4, root .25, lower .35; y = 20: lower .7, upper .3.
    struct Vertex { int x, y, parent; const char* links; };
    const Vertex strip[6] = {{-1, 0, 0, "1 1 0.2"},         {1, 0, 0, "1 1 0.2"},
                             {-1, 10, 1, "2 0 0.25 2 0.35"}, {1, 10, 1, "2 0 0.25 2 0.35"},
                             {-1, 20, 2, "1 1 0.3"},         {1, 20, 2, "1 1 0.3"}};
    auto vertex = [&](int i) {
        const Vertex& p = strip[i];
        x << p.parent << ' ' << p.x << ' ' << p.y << " 0 0 0 1 " << (p.x + 1) / 2.0 << ' ' << p.y / 20.0 << ' '
          << p.links << '\n';
    };
    for (int a : {0, 2}) {  // two quads, two triangles each, counter-clockwise seen from +z
        for (const auto& triangle : {std::vector<int>{a, a + 1, a + 3}, std::vector<int>{a, a + 3, a + 2}}) {
            x << "skin.bmp\n";
            for (int i : triangle) vertex(i);
        }
    }
    x << "end\n";
    return detail::write(dir / "animated.smd", x.str());
}

// ---------------------------------------------------------------------------------------------
// BVH: ROOT Hips (OFFSET 0 0 0, 6 channels Xposition Yposition Zposition Zrotation Xrotation
// Yrotation) > JOINT Chest (OFFSET 0 10 0, 3 channels Zrotation Yrotation Xrotation) > End Site,
// i.e. 9 values a frame; "Frames:" is frame_lines.size(), Frame Time 0.0333333, then the lines
// verbatim (a test may give 8 or 10 values, or "nan"). Written to dir/name.
// assimp 5.2.5 reads the values as one stream of numbers, ignoring line ends:
//  * a line with 10 values: accepted silently; every later value shifts by one (the next frame
//    starts with the extra value) and the file's last value is ignored; on the last line, the
//    extra value is just ignored;
//  * a line with 8 values (anywhere): refused, "<path>:<last line + 1> - Unexpected end of file
//    while trying to read a float";
//  * "nan": accepted silently; that frame's rotation key of that joint is a NaN quaternion.
inline std::filesystem::path bvh_with_values(const std::filesystem::path& dir, const std::string& name,
                                             const std::vector<std::string>& frame_lines) {
    std::string text = R"(HIERARCHY
ROOT Hips
{
	OFFSET 0 0 0
	CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
	JOINT Chest
	{
		OFFSET 0 10 0
		CHANNELS 3 Zrotation Yrotation Xrotation
		End Site
		{
			OFFSET 0 10 0
		}
	}
}
MOTION
)";
    text += "Frames: " + std::to_string(frame_lines.size()) + "\nFrame Time: 0.0333333\n";
    for (const std::string& line : frame_lines) text += line + "\n";
    return detail::write(dir / name, text);
}

// 4 valid frames: Hips moves up and turns, Chest bends; every angle differs between frames.
// assimp 5.2.5 reads: nodes Hips (with a mesh assimp makes for the skeleton: 3 bones, 1
// influence) > Chest > EndSite_Chest; animation "Motion", 30.0000286 ticks/s (1/0.0333333),
// duration 3; channels Hips (4 position, 4 rotation, 1 scaling keys) and Chest (1 position,
// 4 rotation, 1 scaling), pre/post state DEFAULT.
inline std::filesystem::path bvh_valid(const std::filesystem::path& dir) {
    return bvh_with_values(dir, "valid.bvh",
                           {"0 0 0 0 0 0 0 0 0",
                            "0 1 0 5 10 15 -5 20 10",
                            "0 2 0 10 20 30 -10 40 20",
                            "0 3 0 15 30 45 -15 60 30"});
}

// ---------------------------------------------------------------------------------------------
// The first 40% of the bytes of a binary FBX (`source`, e.g.
// /usr/share/assimp/models/FBX/huesitos.fbx): the header is intact, the node records stop mid-way.
// assimp 5.2.5 refuses huesitos.fbx cut so (44625 of 111564 bytes): ReadFile returns null,
// "FBX-Tokenize (offset 0x328a) block offset is out of range".
inline std::filesystem::path fbx_truncated(const std::filesystem::path& dir, const std::filesystem::path& source) {
    std::ifstream in(source, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (!in || bytes.empty()) throw std::runtime_error("cannot read " + source.string());
    return detail::write(dir / ("truncated_" + source.filename().string()), bytes.substr(0, bytes.size() * 2 / 5));
}

}  // namespace quatvk::test::assimp_files
