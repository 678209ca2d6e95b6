// SPDX-License-Identifier: MIT
// The specify command line: argument parsing, store opening, printing.
#include "executor/specify/cli.h"

#include <iostream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "executor/specify/hook.h"
#include "executor/specify/specifier.h"

namespace rkg::executor::specify {

namespace {

int usage() {
  std::cerr << "usage: rkg specify --db PATH \"CONTEXT\" [--image FILE] "
               "[--method symbolic|canonical|image|combined] [--kb DIR | --no-kb] [--load-kb DIR] "
               "[--scenes DIR] [--json] [--scene FILE --seed N [--save-frame PNG]]\n"
               "  the bundled knowledge base (ontology/kb) is loaded into the store unless it is "
               "there already;\n"
               "  --kb DIR uses another one, --no-kb only what the store holds, --load-kb DIR "
               "loads DIR even if a knowledge base is there\n"
               "  --scene/--seed render the first camera frame of a simulator scene as the image\n";
  return 2;
}

}  // namespace

int specifyMain(int argc, char** argv) {
  std::string db, context, image, kbDir, loadDir, scenes, scene, saveFrame;
  bool noKb = false;
  unsigned seed = 0;
#ifdef RKG_SPECIFY_KB_DIR
  kbDir = RKG_SPECIFY_KB_DIR;  // the bundled knowledge base, ontology/kb
#endif
#ifdef RKG_SPECIFY_SCENES_DIR
  scenes = RKG_SPECIFY_SCENES_DIR;
#endif
  Method method = Method::Combined;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string { return i + 1 < argc ? argv[++i] : std::string(); };
    if (a == "--db")
      db = value();
    else if (a == "--image")
      image = value();
    else if (a == "--load-kb")
      loadDir = value();
    else if (a == "--kb")
      kbDir = value();
    else if (a == "--no-kb")
      noKb = true;
    else if (a == "--scenes")
      scenes = value();
    else if (a == "--json")
      json = true;
    else if (a == "--scene")
      scene = value();
    else if (a == "--save-frame")
      saveFrame = value();
    else if (a == "--seed")
      seed = static_cast<unsigned>(std::stoul(value()));
    else if (a == "--method") {
      const auto m = parseMethod(value());
      if (!m) return usage();
      method = *m;
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      return usage();
    } else if (context.empty()) {
      context = a;
    } else {
      return usage();
    }
  }
  if (db.empty() || context.empty() || (noKb && !loadDir.empty())) return usage();
  try {
    storage::QuadStore store(db);
    SpecifierConfig config;
    config.scenesDir = scenes;
    if (!loadDir.empty()) {
      std::cerr << "loaded " << loadKnowledgeBase(store, loadDir, config) << " quads\n";
    } else if (!noKb && !kbDir.empty()) {
      if (const std::size_t n = ensureKnowledgeBase(store, kbDir, config); n > 0)
        std::cerr << "loaded the knowledge base " << kbDir << ": " << n << " quads\n";
    }
    const Specifier specifier(config);
    SpecifyRequest request;
    request.context = context;
    request.method = method;
    if (!image.empty()) {
      request.image = cv::imread(image, cv::IMREAD_COLOR);
      if (request.image.empty()) {
        std::cerr << "cannot read image " << image << "\n";
        return 1;
      }
    }
    if (!scene.empty()) {
      request.image = specifier.renderFrame(scene, seed);
      if (!saveFrame.empty()) cv::imwrite(saveFrame, request.image);
    }
    const auto txn = store.read();
    const Specification spec = specifier.specify(txn, request);
    const nlohmann::json j = toJson(spec);
    if (json) {
      std::cout << j.dump(2) << "\n";
      return spec.found ? 0 : 1;
    }
    if (!spec.found) {
      std::cout << "no specification for \"" << context << "\"\n"
                << j["explanation"].dump(2) << "\n";
      return 1;
    }
    std::cout << "constraints (" << spec.signature << ", " << spec.controlMode << "):\n";
    for (const Constraint& c : spec.constraints) {
      std::cout << "  " << c.type << "  node=" << c.node << "  points=\"" << c.points
                << "\"  targets=";
      for (const std::string& t : c.targets) std::cout << t << " ";
      std::cout << "\n";
    }
    std::cout << "tree: " << j["tree"].get<std::string>() << "\n";
    std::cout << "explanation (" << spec.path << ", from " << spec.chosen << "):\n"
              << j["explanation"].dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "specify: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace rkg::executor::specify
