// Editing the model's parameters: one field per parameter (from pillar::param_table), its unit
// and range shown, invalid input refused in place with the reason; k_n from E, nu and l (Hertz);
// "Apply" restarts the run and says when a new packing is needed.
#pragma once
#include <QWidget>
#include <map>

#include "pillar/params.h"

class QLineEdit;
class QLabel;
class QPushButton;
class QComboBox;

namespace ui {

class ParameterPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ParameterPanel(QWidget* parent = nullptr);
  void show_params(const pillar::Params& p);  // the current run's values
  void load(const pillar::Params& p);         // into the fields only (a preset), not yet applied
  // The edited parameters if valid; otherwise nullopt and the reason on the panel.
  std::optional<pillar::Params> edited(QString* why = nullptr) const;
  void set_text(const QString& key, const QString& text);  // for tests and presets
  bool apply_enabled() const;

 signals:
  void apply_requested(pillar::Params p);

 private:
  void revalidate();
  pillar::Params current_;
  std::map<std::string, QLineEdit*> fields_;
  QComboBox* lever_ = nullptr;
  QLineEdit *youngs_, *poisson_, *length_;
  QLabel *status_, *packing_note_, *quasistatic_, *error_estimate_;
  QPushButton* apply_;
};

}  // namespace ui
