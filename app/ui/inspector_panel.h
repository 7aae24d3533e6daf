// The grain inspector: the selected grain's identity, neighbours within R_c, and the affine fit
// of its neighbourhood over the last interval (eta_s, D2min, speed), beside the view's ellipse,
// and its contacts with their forces.
#pragma once
#include <QLabel>

#include "snapshot.h"

namespace ui {

class InspectorPanel : public QLabel {
  Q_OBJECT
 public:
  explicit InspectorPanel(QWidget* parent = nullptr);
  void show_grain(const sim::Snapshot* s, int grain, const QString& field_label, float field_value);

 private:
  static QString contacts_text(const sim::InspectedGrain& g, int grain);
};

}  // namespace ui
