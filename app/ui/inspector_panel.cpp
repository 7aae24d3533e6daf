#include "inspector_panel.h"

#include <cmath>

#include "affine_local.h"
#include "pillar/measure.h"

namespace ui {

namespace {
QString partner_name(int partner) {
  if (partner == pillar::measure::kTopBar) return "top bar";
  if (partner == pillar::measure::kBottomBar) return "bottom bar";
  return QString("grain %1").arg(partner);
}
}  // namespace

// The grain's contacts (F_n, F_t, sliding at the Coulomb limit) and what the substrate does.
QString InspectorPanel::contacts_text(const sim::InspectedGrain& g, int grain) {
  if (g.grain != grain) return "<br><i>contacts: waiting for the engine</i><br>";
  QString t = QString("<br><b>Forces</b> (m g &mu;)<br>speed %1 v<sub>c</sub>, &omega; %2 v<sub>c</sub>/R<br>")
                  .arg(g.speed_vc, 0, 'g', 3).arg(g.omega_vc_per_R, 0, 'g', 3);
  if (g.contacts.empty()) {
    t += "no contacts<br>";
  } else {
    t += QString("%1 contact%2:<table cellspacing=4><tr><th align=left>with</th><th>F<sub>n</sub></th>"
                 "<th>F<sub>t</sub></th><th></th></tr>").arg(g.contacts.size()).arg(g.contacts.size() == 1 ? "" : "s");
    for (const auto& c : g.contacts)
      t += QString("<tr><td>%1</td><td align=right>%2</td><td align=right>%3</td><td>%4</td></tr>")
               .arg(partner_name(c.partner)).arg(c.fn_mgmu, 0, 'f', 3).arg(c.ft_mgmu, 0, 'f', 3)
               .arg(c.sliding ? "sliding" : "");
    t += "</table>";
  }
  t += QString("sum of contact forces (%1, %2)<br>substrate friction (%3, %4): %5<br>")
           .arg(g.contact_fx_mgmu, 0, 'f', 3).arg(g.contact_fy_mgmu, 0, 'f', 3)
           .arg(g.substrate_fx_mgmu, 0, 'f', 3).arg(g.substrate_fy_mgmu, 0, 'f', 3)
           .arg(g.stuck ? "stuck (the contact force is below m g &mu;)" : "sliding or free");
  return t;
}

InspectorPanel::InspectorPanel(QWidget* parent) : QLabel(parent) {
  setAlignment(Qt::AlignTop | Qt::AlignLeft);
  setWordWrap(true);
  setTextFormat(Qt::RichText);
  setMargin(8);
  show_grain(nullptr, -1, "", NAN);
}

void InspectorPanel::show_grain(const sim::Snapshot* s, int grain, const QString& field_label, float value) {
  if (!s || grain < 0 || grain >= s->scene.size()) {
    setText("<b>Grain inspector</b><p>Double-click a grain in the view. Its neighbours within "
            "R<sub>c</sub> = 1.25 D are ringed, and the orange curve shows how the best affine map J "
            "deforms their circle over the last interval (strain magnified 10&times;). D<sup>2</sup><sub>min</sub> "
            "is what J cannot explain: the non-affine motion.</p>");
    return;
  }
  const LocalFit fit = local_affine_fit(*s, grain);
  const bool large = s->scene.radius[grain] > 0.45f;
  QString text = QString("<b>Grain %1</b> (%2, R = %3 D)<br>position (%4, %5) D<br>neighbours within 1.25 D: %6<br>")
                     .arg(grain).arg(large ? "large" : "small").arg(s->scene.radius[grain], 0, 'f', 3)
                     .arg(s->scene.xy[2 * grain], 0, 'f', 2).arg(s->scene.xy[2 * grain + 1], 0, 'f', 2)
                     .arg(fit.neighbours.size());
  if (fit.valid) {
    text += QString("<br><b>Affine fit over %1 R/v<sub>c</sub></b><br>J = [[%2, %3], [%4, %5]]<br>"
                    "&eta;<sub>s</sub> = %6<br>D<sup>2</sup><sub>min</sub> = %7 R<sup>2</sup><br>mean speed %8 v<sub>c</sub><br>")
                .arg(s->interval_R_over_vc, 0, 'f', 3).arg(fit.J[0], 0, 'f', 4).arg(fit.J[1], 0, 'f', 4)
                .arg(fit.J[2], 0, 'f', 4).arg(fit.J[3], 0, 'f', 4).arg(fit.eta_s, 0, 'g', 3)
                .arg(fit.d2min_R2, 0, 'g', 3).arg(fit.speed_vc, 0, 'g', 3);
  } else {
    text += "<br>The affine fit needs one interval of motion (run a little), and at least 3 non-collinear neighbours.<br>";
  }
  text += contacts_text(s->inspected, grain);
  if (!field_label.isEmpty()) text += QString("<br>%1: %2").arg(field_label.toHtmlEscaped()).arg(value, 0, 'g', 4);
  setText(text);
}

}  // namespace ui
