#include "filter_adaseg.h"

#include "adaseg/colours.hpp"
#include "adaseg/progress.hpp"
#include "adaseg/option_words.hpp"
#include "adaseg/segment.hpp"

#include <QAction>
#include <QApplication>
#include <QFile>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QPushButton>
#include <QStringList>
#include <QTextStream>
#include <QTimer>

#include <algorithm>
#include <exception>
#include <map>
#include <string>
#include <vector>

namespace {

// The MeshLab parameter names, in declaration order (a .mlx script lists them in this order).
const char* const kSigma = "sigma";
const char* const kNormals = "normals";
const char* const kRelocation = "relocation";
const char* const kCurvatureGain = "curvature_gain";
const char* const kConnectivity = "connectivity";
const char* const kReference = "reference";
const char* const kSmallSegments = "small_segments";
const char* const kMinSegment = "min_segment_neighbourhoods";

// An enum parameter's choices: the core's words, in the core's order (MeshLab stores the index).
template <class E>
QStringList choices() {
  QStringList names;
  for (const std::string& word : adaseg::option_words<E>()) names << QString::fromStdString(word);
  return names;
}

template <class E>
E choice_at(int index) {
  const auto& list = adaseg::OptionWords<E>::list;
  return list[static_cast<std::size_t>(std::clamp<int>(index, 0, static_cast<int>(list.size()) - 1))].second;
}

QString without_ampersand(QString s) { return s.remove('&'); }

// A face's label: the one most of its vertices carry, ignoring unassigned (-1) vertices;
// a tie goes to the smallest label; -1 when no vertex has one.
int face_label(const CFaceO& f, const std::vector<int>& vertex_labels, const CMeshO& m) {
  std::map<int, int> votes;
  for (int k = 0; k < f.VN(); ++k) {
    const int l = vertex_labels[vcg::tri::Index(m, f.cV(k))];
    if (l >= 0) ++votes[l];
  }
  int best = -1, best_votes = 0;
  for (const auto& [label, n] : votes)
    if (n > best_votes) best = label, best_votes = n;
  return best;
}

vcg::Color4b colour_of(int label) {
  const adaseg::Rgb c = adaseg::segment_colour(label);
  return vcg::Color4b(c[0], c[1], c[2], 255);
}

}  // namespace

FilterAdasegPlugin::FilterAdasegPlugin() {
  typeList << FP_SELF_ADAPTIVE_SEGMENTATION;
  for (FilterIDType tt : types()) actionList << new QAction(filterName(tt), this);
  // Under meshlab the main window is built after the plugins are loaded; the timer runs once
  // the event loop does. meshlabserver never finds a main window, so it adds nothing.
  if (qobject_cast<QApplication*>(QCoreApplication::instance()))
    QTimer::singleShot(0, this, [this] { addSegmentationMenu(100); });
}

QString FilterAdasegPlugin::pluginName() const { return "FilterAdaseg"; }

QString FilterAdasegPlugin::filterName(FilterIDType filter) const {
  switch (filter) {
    case FP_SELF_ADAPTIVE_SEGMENTATION: return "Self-Adaptive Segmentation";
    default: return "";
  }
}

QString FilterAdasegPlugin::filterInfo(FilterIDType filter) const {
  switch (filter) {
    case FP_SELF_ADAPTIVE_SEGMENTATION:
      return "Segments a point cloud (or a mesh's vertices) into smooth regions by self-adaptive "
             "region growing (adaseg). The segment label is stored in the per-vertex quality "
             "(-1: unassigned) and shown as per-vertex colour; faces get the label most of "
             "their vertices carry, in face quality and face colour. The radius alpha, the "
             "number of segments and the time per stage are written to the log.";
    default: return "";
  }
}

MeshFilterInterface::FilterClass FilterAdasegPlugin::getClass(QAction*) {
  return MeshFilterInterface::PointSet;
}

MeshFilterInterface::FILTER_ARITY FilterAdasegPlugin::filterArity(QAction*) const {
  return SINGLE_MESH;
}

int FilterAdasegPlugin::getRequirements(QAction*) {
  return MeshModel::MM_VERTQUALITY | MeshModel::MM_VERTCOLOR;
}

int FilterAdasegPlugin::getPreConditions(QAction*) const { return MeshModel::MM_NONE; }

int FilterAdasegPlugin::postCondition(QAction*) const {
  return MeshModel::MM_VERTQUALITY | MeshModel::MM_VERTCOLOR | MeshModel::MM_FACEQUALITY |
         MeshModel::MM_FACECOLOR;
}

void FilterAdasegPlugin::initParameterSet(QAction*, MeshModel&, RichParameterList& parlst) {
  const adaseg::Params d{};  // every default comes from the core
  parlst.addParam(RichDynamicFloat(
      kSigma, static_cast<float>(d.sigma.value_or(0.005)), 0.0f, 1.0f, "Sigma (normal threshold)",
      "A neighbour joins a segment when 1 - |cos| of the angle between its normal and the seed's "
      "is below sigma, 0 < sigma <= 1. Smaller: more segments; 1: one segment per connected part."));
  parlst.addParam(RichEnum(kNormals, adaseg::option_index(d.normal_method), choices<adaseg::NormalMethod>(),
                           "Normals (Eq. 8 solver)",
                           "Used only with noise relocation off: PCA, robust reweighted fit, or the "
                           "Ceres reference solver."));
  parlst.addParam(RichEnum(kRelocation, adaseg::option_index(d.relocation),
                           choices<adaseg::NoiseRelocation>(), "Noise relocation (Eq. 9)",
                           "On: points are relocated onto their robust local plane, whose normal "
                           "is the point's normal."));
  parlst.addParam(RichEnum(kCurvatureGain, adaseg::option_index(d.curvature_gain),
                           choices<adaseg::CurvatureGain>(), "Curvature gain (Eq. 12)",
                           "G in Eq. 12: one, or the gain as printed in the paper."));
  parlst.addParam(RichEnum(kConnectivity, adaseg::option_index(d.connectivity),
                           choices<adaseg::ConnectivityRule>(), "Connectivity",
                           "Two neighbours are connected when their curvature is below the mean "
                           "curvature of a neighbourhood: mutual, each below the other's; own, each "
                           "below its own."));
  parlst.addParam(RichEnum(kReference, adaseg::option_index(d.normal_reference),
                           choices<adaseg::NormalReference>(), "Normal reference",
                           "Candidates are compared with the normal of the current seed or of the "
                           "segment's first seed."));
  parlst.addParam(RichEnum(kSmallSegments, adaseg::option_index(d.small_segments),
                           choices<adaseg::SmallSegmentPolicy>(), "Small segments",
                           "Merge into a neighbouring segment, unassign (label -1), or keep."));
  parlst.addParam(RichFloat(kMinSegment, static_cast<float>(d.min_segment_neighbourhoods),
                            "Min segment (neighbourhoods)",
                            "A segment is small when it has fewer points than this many mean "
                            "neighbourhoods."));
}

bool FilterAdasegPlugin::applyFilter(QAction* action, MeshDocument& md,
                                     const RichParameterList& par, vcg::CallBackPos* cb) {
  if (ID(action) != FP_SELF_ADAPTIVE_SEGMENTATION) return fail("Unknown filter");
  MeshModel* mm = md.mm();
  if (!mm) return fail("Self-Adaptive Segmentation: there is no current layer.");
  CMeshO& m = mm->cm;
  if (m.vn <= 0)
    return fail("Self-Adaptive Segmentation: the current layer has no vertices; it needs a "
                "point cloud or a mesh with vertices.");
  try {
    adaseg::Params params;
    params.sigma = par.getDynamicFloat(kSigma);
    params.normal_method = choice_at<adaseg::NormalMethod>(par.getEnum(kNormals));
    params.relocation = choice_at<adaseg::NoiseRelocation>(par.getEnum(kRelocation));
    params.curvature_gain = choice_at<adaseg::CurvatureGain>(par.getEnum(kCurvatureGain));
    params.connectivity = choice_at<adaseg::ConnectivityRule>(par.getEnum(kConnectivity));
    params.normal_reference = choice_at<adaseg::NormalReference>(par.getEnum(kReference));
    params.small_segments = choice_at<adaseg::SmallSegmentPolicy>(par.getEnum(kSmallSegments));
    params.min_segment_neighbourhoods = par.getFloat(kMinSegment);
    adaseg::validate(params);

    // The live vertices, in their order in the layer.
    std::vector<CVertexO*> vertices;
    vertices.reserve(static_cast<std::size_t>(m.vn));
    for (auto& v : m.vert)
      if (!v.IsD()) vertices.push_back(&v);
    adaseg::Points points(static_cast<Eigen::Index>(vertices.size()), 3);
    for (std::size_t i = 0; i < vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) points(static_cast<Eigen::Index>(i), k) = vertices[i]->P()[k];

    // One bar over the whole run: the core reports each stage's fraction; the stages are
    // counted as they come (about nine of them). MeshLab is called only when the percentage
    // or the stage changes (meshlabserver prints every call).
    std::string last_stage;
    int stages_seen = 0, last_percent = -1;
    const adaseg::ProgressCallback progress = [&, cb](const std::string& stage, double fraction) {
      if (!cb) return true;
      if (stage != last_stage) ++stages_seen;
      constexpr double kStages = 9;
      const double done = (std::min<double>(stages_seen, kStages) - 1 + std::clamp(fraction, 0.0, 1.0)) / kStages;
      const int percent = std::clamp(static_cast<int>(done * 100.0), 0, 99);
      if (percent == last_percent && stage == last_stage) return true;
      last_percent = percent, last_stage = stage;
      return cb(percent, ("Self-Adaptive Segmentation: " + stage).c_str());
    };
    const adaseg::Result r = adaseg::segment(points, params, progress);

    mm->updateDataMask(MeshModel::MM_VERTQUALITY | MeshModel::MM_VERTCOLOR);
    std::vector<int> by_index(m.vert.size(), -1);  // indexed like m.vert, for faces
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const int label = r.labels[i];
      vertices[i]->Q() = static_cast<Scalarm>(label);
      vertices[i]->C() = colour_of(label);
      by_index[vcg::tri::Index(m, vertices[i])] = label;
    }
    if (m.fn > 0) {
      mm->updateDataMask(MeshModel::MM_FACEQUALITY | MeshModel::MM_FACECOLOR);
      for (auto& f : m.face) {
        if (f.IsD()) continue;
        const int label = face_label(f, by_index, m);
        f.Q() = static_cast<Scalarm>(label);
        f.C() = colour_of(label);
      }
    }

    Log("Self-Adaptive Segmentation: %d points, alpha %g, sigma %g, %d segments",
        static_cast<int>(vertices.size()), r.analysis.radius, r.sigma,
        static_cast<int>(r.segment_count));
    double total = 0;
    for (const auto& t : r.timings) {
      Log("  %s: %.3f s", t.stage.c_str(), t.seconds);
      total += t.seconds;
    }
    Log("  total: %.3f s", total);
    reportLine(QString("event applied %1 points %2 segments")
                   .arg(vertices.size()).arg(r.segment_count));
    return true;
  } catch (const adaseg::Cancelled&) {
    return fail("Self-Adaptive Segmentation: cancelled.");
  } catch (const std::exception& e) {
    return fail(QString("Self-Adaptive Segmentation: ") + QString::fromStdString(e.what()));
  } catch (...) {
    return fail("Self-Adaptive Segmentation: unknown error.");
  }
}

// The GUI shows errorMessage; meshlabserver prints only the log, so the message goes to both.
bool FilterAdasegPlugin::fail(const QString& message) {
  errorMessage = message;
  Log(message.toStdString());
  return false;
}

void FilterAdasegPlugin::addSegmentationMenu(int attempts_left) {
  QMainWindow* window = nullptr;
  for (QWidget* w : QApplication::topLevelWidgets())
    if (auto* mw = qobject_cast<QMainWindow*>(w)) window = mw;
  QMenu* filters = nullptr;
  if (window)
    for (QAction* a : window->menuBar()->actions())
      if (a->menu() && without_ampersand(a->text()) == "Filters") filters = a->menu();
  // The Filters menu is filled after the plugins load; wait until it holds our action.
  bool filled = false;
  if (filters)
    for (QAction* a : filters->actions())
      if (a->menu() && without_ampersand(a->text()) == "Point Set") filled = true;
  if (!filled) {
    if (attempts_left > 0)
      QTimer::singleShot(100, this, [this, attempts_left] { addSegmentationMenu(attempts_left - 1); });
    return;
  }
  filters_menu_ = filters;
  segmentation_menu_ = new QMenu(tr("Segmentation"), filters);
  segmentation_menu_->setObjectName("adasegSegmentationMenu");
  for (QAction* a : actionList) segmentation_menu_->addAction(a);
  filters->addMenu(segmentation_menu_);
  reportMenus("inserted");
  // For the GUI test: where the entries are on screen once the menus open.
  connect(filters, &QMenu::aboutToShow, this,
          [this] { QTimer::singleShot(200, this, [this] { reportMenus("shown Filters"); }); });
  connect(segmentation_menu_, &QMenu::aboutToShow, this,
          [this] { QTimer::singleShot(200, this, [this] { reportMenus("shown Segmentation"); }); });
  // And where the parameter dialog's Apply and Close buttons are, once the filter was chosen.
  for (QAction* a : actionList)
    connect(a, &QAction::triggered, this, [this, window] {
      QTimer::singleShot(700, this, [this, window] {
        for (QPushButton* b : window->findChildren<QPushButton*>())
          if (b->isVisible() && (without_ampersand(b->text()) == "Apply" ||
                                 without_ampersand(b->text()) == "Close")) {
            const QPoint p = b->mapToGlobal(QPoint(0, 0));
            reportLine(QString("geometry %1 %2 %3 %4 %5")
                           .arg(without_ampersand(b->text()))
                           .arg(p.x()).arg(p.y()).arg(b->width()).arg(b->height()));
          }
        reportLine("event dialog");
      });
    });
}

void FilterAdasegPlugin::reportLine(const QString& line) {
  const QByteArray path = qgetenv("ADASEG_MESHLAB_MENU_REPORT");
  if (path.isEmpty()) return;
  QFile file(QString::fromLocal8Bit(path));
  if (!file.open(QIODevice::Append | QIODevice::Text)) return;
  QTextStream(&file) << line << "\n";
}

// With ADASEG_MESHLAB_MENU_REPORT=path, appends to that file what the Filters menu holds: one
// line per submenu ("Filters > Point Set") and per action of the Point Set and Segmentation
// submenus ("Filters > Segmentation > Self-Adaptive Segmentation"), and, once a menu is on
// screen, the global rectangle of its entries ("geometry Filters > Segmentation x y w h")
// and whether each is enabled ("enabled Filters > Segmentation > Self-Adaptive Segmentation").
void FilterAdasegPlugin::reportMenus(const QString& event) {
  const QByteArray path = qgetenv("ADASEG_MESHLAB_MENU_REPORT");
  if (path.isEmpty() || !filters_menu_) return;
  QFile file(QString::fromLocal8Bit(path));
  if (!file.open(QIODevice::Append | QIODevice::Text)) return;
  QTextStream out(&file);
  out << "event " << event << "\n";
  auto geometry = [&out](QMenu* menu, QAction* a, const QString& name) {
    if (!menu->isVisible()) return;
    const QRect r = menu->actionGeometry(a);
    const QPoint p = menu->mapToGlobal(r.topLeft());
    out << "geometry " << name << " " << p.x() << " " << p.y() << " " << r.width() << " "
        << r.height() << "\n";
    out << (a->isEnabled() ? "enabled " : "disabled ") << name << "\n";
  };
  if (QWidget* bar = filters_menu_->parentWidget())
    if (auto* mb = qobject_cast<QMenuBar*>(bar))
      for (QAction* a : mb->actions())
        if (a->menu() == filters_menu_) {
          const QRect r = mb->actionGeometry(a);
          const QPoint p = mb->mapToGlobal(r.topLeft());
          out << "geometry Filters " << p.x() << " " << p.y() << " " << r.width() << " "
              << r.height() << "\n";
        }
  for (QAction* a : filters_menu_->actions()) {
    if (!a->menu()) continue;
    const QString title = without_ampersand(a->text());
    out << "Filters > " << title << "\n";
    geometry(filters_menu_, a, "Filters > " + title);
    if (title == "Point Set" || title == "Segmentation")
      for (QAction* b : a->menu()->actions()) {
        out << "Filters > " << title << " > " << without_ampersand(b->text()) << "\n";
        geometry(a->menu(), b, "Filters > " + title + " > " + without_ampersand(b->text()));
      }
  }
}

MESHLAB_PLUGIN_NAME_EXPORTER(FilterAdasegPlugin)
