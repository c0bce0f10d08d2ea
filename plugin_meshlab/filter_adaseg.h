// The MeshLab filter "Self-Adaptive Segmentation" for Debian 12's MeshLab 2020.09
// (MeshFilterInterface). It only converts: the vertices become adaseg's points, the core
// segments them, and the labels come back as per-vertex quality and colour (faces: the
// majority label of their vertices). No part of the method lives here.
#pragma once

#include <common/interfaces.h>

#include <QObject>

class QMenu;

class FilterAdasegPlugin : public QObject, public MeshFilterInterface {
  Q_OBJECT
  MESHLAB_PLUGIN_IID_EXPORTER(MESH_FILTER_INTERFACE_IID)
  Q_INTERFACES(MeshFilterInterface)

 public:
  enum { FP_SELF_ADAPTIVE_SEGMENTATION };

  FilterAdasegPlugin();

  QString pluginName() const override;
  QString filterName(FilterIDType filter) const override;
  QString filterInfo(FilterIDType filter) const override;
  FilterClass getClass(QAction* a) override;
  FILTER_ARITY filterArity(QAction*) const override;
  int getRequirements(QAction*) override;
  int getPreConditions(QAction*) const override;
  int postCondition(QAction*) const override;
  void initParameterSet(QAction*, MeshModel& m, RichParameterList& parlst) override;
  bool applyFilter(QAction* action, MeshDocument& md, const RichParameterList& par,
                   vcg::CallBackPos* cb) override;

 private:
  bool fail(const QString& message);
  // Filters > Segmentation: MeshLab 2020.09 places filters only by getClass() bits, so the
  // submenu is added to the main window's Filters menu once that window exists. Does nothing
  // where there is no main window (meshlabserver).
  void addSegmentationMenu(int attempts_left);
  void reportMenus(const QString& event);
  void reportLine(const QString& line);
  QMenu* filters_menu_ = nullptr;
  QMenu* segmentation_menu_ = nullptr;
};
