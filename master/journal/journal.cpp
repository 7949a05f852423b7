// The journal and the resume.
#include "journal/journal.h"

#include "canvas/canvas_json.h"
#include "canvas/document.h"
#include "core/error.h"
#include "core/hash.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <fcntl.h>
#include <fstream>
#include <iterator>
#include <limits>
#include <unistd.h>

namespace npr {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

std::string hexOf(const std::vector<uint8_t>& bytes) {
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string s;
    s.reserve(bytes.size() * 2);
    for (uint8_t b : bytes)
        s += kDigits[b >> 4], s += kDigits[b & 15];
    return s;
}

bool bytesOf(const std::string& hex, std::vector<uint8_t>& out) {
    if (hex.size() % 2)
        return false;
    out.clear();
    for (size_t i = 0; i < hex.size(); i += 2) {
        const auto digit = [](char c) {
            return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
        };
        const int hi = digit(hex[i]), lo = digit(hex[i + 1]);
        if (hi < 0 || lo < 0)
            return false;
        out.push_back(uint8_t(hi * 16 + lo));
    }
    return true;
}

fs::path checkpointDir(const fs::path& dir, uint64_t frame) {
    return dir / ("checkpoint-" + std::to_string(frame));
}
fs::path eventsFile(const fs::path& dir, uint64_t frame) {
    return dir / ("events-" + std::to_string(frame) + ".jsonl");
}

/// Frames of the complete checkpoints in `dir`, oldest first.
std::vector<uint64_t> checkpoints(const fs::path& dir) {
    std::vector<uint64_t> out;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("checkpoint-", 0) != 0 || !fs::exists(entry.path() / "COMPLETE"))
            continue;
        try {
            out.push_back(std::stoull(name.substr(11)));
        } catch (const std::exception&) {
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

/// Writes `bytes` to `file` whole (a temporary file renamed) and on disk before it returns: the
/// event naming it may be synced before the file would otherwise be.
void writeFileDurably(const fs::path& file, const std::vector<uint8_t>& bytes) {
    fs::path part = file;
    part += ".part";
    const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    bool ok = fd >= 0 && ::write(fd, bytes.data(), bytes.size()) == ssize_t(bytes.size()) &&
              ::fdatasync(fd) == 0;
    if (fd >= 0)
        ::close(fd);
    std::error_code ec;
    if (ok)
        fs::rename(part, file, ec);
    if (!ok || ec)
        throw InputError(file, "cannot write the journal's texture");
}

/// Flushes the file system holding `dir` (the document's files, contacts.json, the folder).
void syncFolder(const fs::path& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd < 0)
        return;
    ::syncfs(fd);
    ::close(fd);
}

} // namespace

Journal::Journal(fs::path dir, double checkpointSeconds, const Canvas& canvas,
                 const std::map<int, const ContactTools*>& sources, const std::string& scene,
                 const ui::Interface* ui, bool keepHistory)
    : dir_(std::move(dir)), checkpointSeconds_(checkpointSeconds), sources_(sources), ui_(ui),
      keepHistory_(keepHistory) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec)
        throw InputError(dir_, "cannot create the journal folder: " + ec.message());
    {
        std::ofstream out(dir_ / "scene.json", std::ios::trunc);
        out << scene << "\n";
        if (!out)
            throw InputError(dir_ / "scene.json", "cannot write the journal");
    }
    frame_ = canvas.frame();
    library_ = &canvas.textures();
    for (const TextureKind kind : {TextureKind::Stroke, TextureKind::Image})
        texturesJournaled_[size_t(kind)] = library_->list(kind).size(); // in the checkpoint
    checkpoint(canvas);
}

Journal::~Journal() {
    if (events_) {
        std::fflush(events_);
        fdatasync(fileno(events_));
        std::fclose(events_);
    }
}

void Journal::write(json& event) {
    journalTextures();
    put(event);
}

void Journal::journalTextures() {
    for (const TextureKind kind : {TextureKind::Stroke, TextureKind::Image}) {
        const auto& list = library_->list(kind);
        size_t& journaled = texturesJournaled_[size_t(kind)];
        journaled = std::min(journaled, list.size()); // another document: its checkpoint has them
        for (; journaled < list.size(); ++journaled) {
            const Texture& t = list[journaled];
            const fs::path file = dir_ / "textures" / (hexDigest(t.hash) + ".tex");
            std::error_code ec;
            if (!fs::exists(file, ec)) {
                fs::create_directories(file.parent_path(), ec);
                writeFileDurably(file, encodeTexture(t));
            }
            json e = {{"e", "texture"},
                      {"kind", toString(kind)},
                      {"index", journaled},
                      {"hash", hexDigest(t.hash)},
                      {"name", t.name}};
            put(e);
        }
    }
}

void Journal::put(json& event) {
    if (!events_)
        return;
    event["f"] = frame_;
    const std::string line = event.dump() + "\n";
    std::fwrite(line.data(), 1, line.size(), events_);
}

void Journal::contactDown(int source, uint32_t contact, glm::vec2 p, int user) {
    json e = {{"e", "down"}, {"s", source}, {"c", contact}, {"p", {p.x, p.y}}, {"u", user}};
    write(e);
}
void Journal::contactMove(int source, uint32_t contact, glm::vec2 p) {
    json e = {{"e", "move"}, {"s", source}, {"c", contact}, {"p", {p.x, p.y}}};
    write(e);
}
void Journal::contactUp(int source, uint32_t contact) {
    json e = {{"e", "up"}, {"s", source}, {"c", contact}};
    write(e);
}
void Journal::parametersChanged(const ParameterBuffer& parameters) {
    json e = {{"e", "parameters"}, {"hex", hexOf(parameters.serialize())}};
    write(e);
}
void Journal::layerAdded(const std::string& name, const LayerDefaults& defaults) {
    json e = {{"e", "addLayer"}, {"name", name}, {"defaults", toJson(defaults)}};
    write(e);
}
void Journal::layerOp(const char* op, uint32_t layer, int to) {
    json e = {{"e", op}, {"layer", layer}};
    if (std::string(op) == "moveLayer")
        e["to"] = to;
    write(e);
}
void Journal::imageLoaded(const fs::path& file, const SourceImageOptions& o) {
    std::error_code ec;
    const fs::path absolute = fs::absolute(file, ec);
    json e = {{"e", "loadImage"},
              {"file", (ec ? file : absolute).string()},
              {"blur", o.blurSigma},
              {"fit", o.fit == SourceImageFit::Stretch ? "stretch" : "cover"},
              {"into", toString(o.into)},
              {"strength", o.strength},
              {"tensorScale", o.tensorScale},
              {"sizeRange", {o.sizeRange[0], o.sizeRange[1]}}};
    write(e);
}

void Journal::stepped(const Canvas& canvas) {
    json e = {{"e", "step"}};
    write(e);
    frame_ = canvas.frame();
    std::fflush(events_);
    const auto now = Clock::now();
    if (now - lastSync_ >= std::chrono::seconds(1)) {
        fdatasync(fileno(events_));
        lastSync_ = now;
    }
    const uint64_t moves = canvas.history() ? canvas.history()->moves() : 0;
    if (moves != undoMoves_ ||
        std::chrono::duration<double>(now - lastCheckpoint_).count() >= checkpointSeconds_)
        checkpoint(canvas);
}

double Journal::secondsSinceCheckpoint() const {
    return std::chrono::duration<double>(Clock::now() - lastCheckpoint_).count();
}

void Journal::checkpoint(const Canvas& canvas) {
    const auto t0 = Clock::now();
    undoMoves_ = canvas.history() ? canvas.history()->moves() : 0;
    const uint64_t frame = canvas.frame();
    const fs::path dir = checkpointDir(dir_, frame);
    std::error_code ec;
    fs::remove_all(dir, ec);
    if (canvas.layers().empty()) {
        // A document needs a layer; before the first one the canvas is its config and frame.
        fs::create_directories(dir);
        const CanvasConfig& c = canvas.config();
        std::ofstream(dir / "canvas.json") << json{{"canvas",
                                                    {{"width", c.width},
                                                     {"height", c.height},
                                                     {"bufferScale", c.bufferScale},
                                                     {"seed", c.seed}}},
                                                   {"frame", canvas.frame()}}
                                                  .dump()
                                           << "\n";
    } else {
        saveDocument(canvas, dir / "document");
    }
    json contacts = json::object();
    for (const auto& [source, tools] : sources_) {
        json list = json::array();
        for (const auto& [id, c] : tools->contacts())
            list.push_back({{"c", id},
                            {"u", c.user},
                            {"last", {c.last.x, c.last.y}},
                            {"carry", c.carry},
                            {"line", c.line},
                            {"start", {c.start.x, c.start.y}}});
        contacts[std::to_string(source)] = list;
    }
    {
        std::ofstream out(dir / "contacts.json", std::ios::trunc);
        out << contacts.dump() << "\n";
        if (!out)
            throw InputError(dir / "contacts.json", "cannot write the journal checkpoint");
    }
    if (ui_) {
        std::ofstream out(dir / "interface.json", std::ios::trunc);
        out << ui::toJson(ui_->state()).dump() << "\n";
        if (!out)
            throw InputError(dir / "interface.json", "cannot write the journal checkpoint");
    }
    // The inputs so far are on disk, nothing of them left in the buffer, before the new file
    // is opened: it may be the same file (a second checkpoint at one frame, as the status
    // page's clear makes), which opening truncates.
    if (events_) {
        std::fflush(events_);
        fdatasync(fileno(events_));
    }
    // Inputs from here on go to a new file; the checkpoint counts once COMPLETE exists. When it
    // cannot be opened the old one goes on taking them.
    std::FILE* next = std::fopen(eventsFile(dir_, frame).c_str(), "w");
    if (!next)
        throw InputError(eventsFile(dir_, frame), "cannot write the journal");
    // On disk before it counts: a power cut must not leave a COMPLETE checkpoint half written.
    syncFolder(dir);
    std::ofstream(dir / "COMPLETE") << frame << "\n";
    syncFolder(dir);
    if (events_)
        std::fclose(events_); // flushed above: closing writes nothing
    events_ = next;
    lastCheckpoint_ = lastSync_ = Clock::now();
    // Keep the two newest checkpoints and the inputs after the older of them; with the
    // history, also the first checkpoint and every input since.
    const auto all = checkpoints(dir_);
    for (size_t i = keepHistory_ ? 1 : 0; i + 2 < all.size(); ++i) {
        fs::remove_all(checkpointDir(dir_, all[i]), ec);
        if (!keepHistory_)
            fs::remove(eventsFile(dir_, all[i]), ec);
    }
    spdlog::debug("journal checkpoint at frame {} in {:.0f} ms", frame,
                  std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
}

bool hasJournal(const fs::path& dir) {
    return !checkpoints(dir).empty();
}

namespace {

/// Frames of the input files in `dir` from `frame` on, oldest first.
std::vector<uint64_t> eventFiles(const fs::path& dir, uint64_t frame) {
    std::vector<uint64_t> out;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("events-", 0) != 0 || entry.path().extension() != ".jsonl")
            continue;
        try {
            const uint64_t f = std::stoull(name.substr(7));
            if (f >= frame)
                out.push_back(f);
        } catch (const std::exception&) {
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

using ContactsBySource = decltype(Resumed::contacts);

/// The checkpoint's canvas: its document, or before the first layer its config and frame.
std::unique_ptr<Canvas> loadCheckpointCanvas(const fs::path& cp) {
    if (!fs::exists(cp / "canvas.json"))
        return loadDocument(cp / "document");
    std::ifstream in(cp / "canvas.json");
    const json j = json::parse(in, nullptr, false);
    CanvasConfig config;
    std::vector<std::string> errors;
    if (!j.is_object() || !j.contains("canvas") || !j.contains("frame") ||
        !j["frame"].is_number_unsigned())
        throw InputError(cp / "canvas.json", "not a journal canvas record");
    readCanvasConfig(j["canvas"], config, errors);
    if (!errors.empty())
        throw InputError(cp / "canvas.json", errors.front());
    auto canvas = std::make_unique<Canvas>(config);
    canvas->restoreCounters(j["frame"].get<uint64_t>(), 1, 1);
    return canvas;
}

/// e[key] as an integer of type T; throws, naming the key, where it is not an integer in T's
/// range (a fraction or one too large, converted, would be undefined behaviour).
template <class T> T integerAt(const json& e, const char* key) {
    const json& v = e.at(key);
    using Limits = std::numeric_limits<T>;
    if (v.is_number_unsigned()) {
        if (v.get<uint64_t>() <= uint64_t(Limits::max()))
            return T(v.get<uint64_t>());
    } else if (v.is_number_integer()) {
        const int64_t i = v.get<int64_t>();
        if (i >= int64_t(Limits::min()) && (i < 0 || uint64_t(i) <= uint64_t(Limits::max())))
            return T(i);
    }
    throw std::runtime_error(std::string("\"") + key + "\" is not an integer from " +
                             std::to_string(Limits::min()) + " to " +
                             std::to_string(Limits::max()) + ": " + v.dump());
}

/// The contacts that were down at the checkpoint, per source (contacts.json).
void readCheckpointContacts(const fs::path& cp, ContactsBySource& out) {
    std::ifstream in(cp / "contacts.json");
    const json contacts = json::parse(in, nullptr, false);
    if (!contacts.is_object())
        throw InputError(cp / "contacts.json", "not a JSON object of contacts per source");
    try {
        for (auto it = contacts.begin(); it != contacts.end(); ++it) {
            auto& map = out[std::stoi(it.key())];
            for (const auto& c : it.value()) {
                ContactTools::Contact contact;
                contact.user = integerAt<int>(c, "u");
                contact.last = {c.at("last").at(0).get<float>(), c.at("last").at(1).get<float>()};
                contact.carry = c.at("carry").get<float>();
                contact.line = c.contains("line") ? integerAt<uint32_t>(c, "line") : 0;
                if (c.contains("start"))
                    contact.start = {c.at("start").at(0).get<float>(),
                                     c.at("start").at(1).get<float>()};
                map[integerAt<uint32_t>(c, "c")] = contact;
            }
        }
    } catch (const std::exception& e) {
        throw InputError(cp / "contacts.json", std::string("malformed contact: ") + e.what());
    }
}

/// The palettes as the checkpoint saved them (interface.json), if it did.
void readCheckpointInterface(const fs::path& cp, ui::InterfaceState& state) {
    if (!fs::exists(cp / "interface.json"))
        return;
    std::ifstream in(cp / "interface.json");
    const json j = json::parse(in, nullptr, false);
    std::vector<std::string> errors;
    ui::fromJson(j, state, errors, (cp / "interface.json").string());
    if (j.is_discarded())
        errors.push_back((cp / "interface.json").string() + ": not JSON");
    if (!errors.empty())
        throw InputError(cp / "interface.json", errors.front());
}

/// Every journaled input from a checkpoint on, with where each came from.
struct JournalEvents {
    std::vector<json> events;
    std::vector<std::pair<fs::path, size_t>> origin; // file and line of each event
    size_t lastStep = 0;                             // events from here on were never shown
};

/// Reads every line first: the inputs after the last step marker were never shown.
JournalEvents readJournalEvents(const fs::path& dir, uint64_t checkpointFrame) {
    JournalEvents out;
    const std::vector<uint64_t> files = eventFiles(dir, checkpointFrame);
    for (size_t k = 0; k < files.size(); ++k) {
        const fs::path file = eventsFile(dir, files[k]);
        std::ifstream in(file);
        size_t lineNo = 0;
        std::string line;
        while (std::getline(in, line)) {
            ++lineNo;
            json e = json::parse(line, nullptr, false);
            if (e.is_discarded() || !e.is_object() || !e.contains("e") || !e["e"].is_string() ||
                !e.contains("f") || !e["f"].is_number_unsigned()) {
                // A torn last line is what a crash leaves; anything earlier is damage.
                if (in.peek() != EOF || k + 1 < files.size())
                    throw InputError(file,
                                     "line " + std::to_string(lineNo) + " is not a journal event");
                break;
            }
            out.events.push_back(std::move(e));
            out.origin.emplace_back(file, lineNo);
            if (out.events.back()["e"] == "step")
                out.lastStep = out.events.size();
        }
    }
    return out;
}

/// A loadImage event's options (a journal written before "into" loads into colour).
SourceImageOptions imageOptionsOf(const json& e) {
    SourceImageOptions o;
    o.blurSigma = e.at("blur").get<float>();
    o.fit = e.at("fit") == "stretch" ? SourceImageFit::Stretch : SourceImageFit::Cover;
    if (e.contains("into") && !imageTargetFrom(e["into"].get<std::string>(), o.into))
        throw std::runtime_error("loads into an unknown buffer " + e["into"].dump());
    o.strength = e.value("strength", 1.0f);
    o.tensorScale = e.value("tensorScale", o.tensorScale);
    if (e.contains("sizeRange"))
        o.sizeRange = {e["sizeRange"].at(0).get<float>(), e["sizeRange"].at(1).get<float>()};
    return o;
}

/// Plays journaled events into the resumed canvas as the run did: contacts through the
/// palettes and each source's contact tools, everything else straight to the canvas.
class JournalReplay {
  public:
    JournalReplay(Resumed& r, ui::Interface& ui, const StepCallback& onStep, fs::path dir)
        : r_(r), canvas_(*r.canvas), ui_(ui), onStep_(onStep), dir_(std::move(dir)) {}

    /// A source's tools, made when it first appears with its contacts from the checkpoint.
    ContactTools& toolsOf(int source) {
        auto& t = tools_[source];
        if (!t) {
            t = std::make_unique<ContactTools>(canvas_);
            t->restore(r_.contacts[source]);
        }
        return *t;
    }

    /// One event; throws what it cannot apply (the caller names the file and line).
    void apply(const json& e, const std::string& op) {
        if (e["f"].get<uint64_t>() != canvas_.frame())
            throw std::runtime_error("belongs to frame " + std::to_string(e["f"].get<uint64_t>()) +
                                     " but the canvas is at " + std::to_string(canvas_.frame()));
        if (op == "step") {
            const ChangeSet& changes = canvas_.step();
            ++r_.replayedFrames;
            if (onStep_)
                onStep_(canvas_, changes);
        } else if (op == "down") {
            const int s = integerAt<int>(e, "s");
            ui_.down(toolsOf(s), s, integerAt<uint32_t>(e, "c"),
                     {e.at("p").at(0).get<float>(), e.at("p").at(1).get<float>()},
                     integerAt<int>(e, "u"));
        } else if (op == "move") {
            const int s = integerAt<int>(e, "s");
            ui_.move(toolsOf(s), s, integerAt<uint32_t>(e, "c"),
                     {e.at("p").at(0).get<float>(), e.at("p").at(1).get<float>()});
        } else if (op == "up") {
            const int s = integerAt<int>(e, "s");
            ui_.up(toolsOf(s), s, integerAt<uint32_t>(e, "c"));
        } else if (op == "parameters") {
            std::vector<uint8_t> bytes;
            std::string error;
            if (!bytesOf(e.at("hex").get<std::string>(), bytes) ||
                !ParameterBuffer::deserialize(bytes, canvas_.parameters(), error))
                throw std::runtime_error("bad parameter buffer " + error);
            canvas_.markParametersChanged();
        } else if (op == "addLayer") {
            LayerDefaults defaults;
            std::vector<std::string> errors;
            fromJson(e.at("defaults"), defaults, errors, "defaults");
            if (!errors.empty())
                throw std::runtime_error(errors.front());
            canvas_.addLayer(e.at("name").get<std::string>(), defaults);
        } else if (op == "removeLayer") {
            canvas_.removeLayer(integerAt<uint32_t>(e, "layer"));
        } else if (op == "activateLayer") {
            canvas_.activateLayer(integerAt<uint32_t>(e, "layer"));
        } else if (op == "showLayer" || op == "hideLayer") {
            canvas_.setLayerVisible(integerAt<uint32_t>(e, "layer"), op == "showLayer");
        } else if (op == "moveLayer") {
            canvas_.moveLayer(integerAt<uint32_t>(e, "layer"), integerAt<int>(e, "to"));
        } else if (op == "texture") {
            texture(e);
        } else if (op == "loadImage") {
            loadSourceImage(e.at("file").get<std::string>(), canvas_.activeStack(),
                            imageOptionsOf(e));
        } else {
            throw std::runtime_error("unknown event \"" + op + "\"");
        }
    }

    /// A texture that joined the library: where the run put it (a capture replayed before it
    /// may have put it there already), its bytes from the journal's textures folder.
    void texture(const json& e) {
        const TextureKind kind = e.at("kind") == "image" ? TextureKind::Image : TextureKind::Stroke;
        const size_t index = integerAt<size_t>(e, "index");
        const std::string hash = e.at("hash").get<std::string>();
        TextureLibrary& library = canvas_.textures();
        const auto& list = library.list(kind);
        if (index < list.size() && hexDigest(list[index].hash) == hash)
            return;
        if (index != list.size())
            throw std::runtime_error("texture " + hash + " was number " + std::to_string(index) +
                                     " but the canvas has " + std::to_string(list.size()));
        const fs::path file = dir_ / "textures" / (hash + ".tex");
        std::ifstream in(file, std::ios::binary);
        const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
        Texture t;
        std::string error;
        if (!in.is_open() || !decodeTexture(bytes, t, error) || hexDigest(t.hash) != hash)
            throw InputError(file, in.is_open() ? "a damaged texture: " + error : "is missing");
        library.append(std::move(t));
    }

    /// The contacts still down when the replay ends.
    void saveContacts() {
        for (auto& [source, t] : tools_)
            r_.contacts[source] = t->contacts();
    }

  private:
    Resumed& r_;
    Canvas& canvas_;
    ui::Interface& ui_;
    const StepCallback& onStep_;
    fs::path dir_;
    std::map<int, std::unique_ptr<ContactTools>> tools_;
};

/// Replays the shown events (up to the last step), naming the file and line of any failure.
void replayJournalEvents(const JournalEvents& journal, JournalReplay& replay) {
    for (size_t i = 0; i < journal.lastStep; ++i) {
        const json& e = journal.events[i];
        const std::string op = e["e"].get<std::string>();
        try {
            replay.apply(e, op);
        } catch (const InputError&) {
            throw;
        } catch (const std::exception& ex) {
            const auto& [file, line] = journal.origin[i];
            throw InputError(file, "line " + std::to_string(line) + " (" + op + "): " + ex.what());
        }
    }
}

/// From checkpoint all[index], replaying its inputs and those of every later checkpoint.
Resumed resumeFrom(const fs::path& dir, const std::vector<uint64_t>& all, size_t index,
                   const UndoOptions& undo, const StepCallback& onStep) {
    Resumed r;
    r.checkpointFrame = all[index];
    const fs::path cp = checkpointDir(dir, r.checkpointFrame);
    r.canvas = loadCheckpointCanvas(cp);
    {
        std::ifstream in(dir / "scene.json");
        std::getline(in, r.scene);
    }
    readCheckpointContacts(cp, r.contacts);
    readCheckpointInterface(cp, r.interface);
    ui::Interface ui(*r.canvas, r.interface);
    r.canvas->enableUndo(undo);
    JournalReplay replay(r, ui, onStep, dir);
    for (const auto& [source, contacts] : r.contacts)
        replay.toolsOf(source);

    const JournalEvents journal = readJournalEvents(dir, all[index]);
    r.droppedEvents = journal.events.size() - journal.lastStep;
    replayJournalEvents(journal, replay);
    replay.saveContacts();
    r.interface = ui.state();
    return r;
}

} // namespace

Resumed replayJournal(const fs::path& dir, const StepCallback& onStep, const UndoOptions& undo) {
    const auto all = checkpoints(dir);
    if (all.empty())
        throw InputError(dir, "holds no complete journal checkpoint (is it a wall.journal.dir?)");
    return resumeFrom(dir, all, 0, undo, onStep);
}

JournalSpan journalSpan(const fs::path& dir) {
    JournalSpan span;
    const auto all = checkpoints(dir);
    if (all.empty())
        return span;
    span.firstFrame = span.lastFrame = all.front();
    for (uint64_t f : eventFiles(dir, all.front())) {
        std::ifstream in(eventsFile(dir, f));
        std::string line;
        while (std::getline(in, line))
            if (line.find("\"e\":\"step\"") != std::string::npos)
                ++span.lastFrame;
    }
    return span;
}

Resumed resumeJournal(const fs::path& dir, const UndoOptions& undo) {
    const auto all = checkpoints(dir);
    if (all.empty())
        throw InputError(dir, "holds no complete journal checkpoint (is it a wall.journal.dir?)");
    for (size_t i = all.size(); i-- > 0;) {
        try {
            return resumeFrom(dir, all, i, undo, {});
        } catch (const InputError& e) {
            if (i == 0)
                throw;
            spdlog::warn("{} (trying the checkpoint before it)", e.what());
        }
    }
    throw InputError(dir, "no checkpoint could be resumed");
}

} // namespace npr
