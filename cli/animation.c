/* The frames are the run's samples interpolated onto an even time grid over the last cycle, so
 * the animation's pace is the model's. The cam is drawn from the run itself: over one cycle the
 * follower traces the lift law, so x against the shaft angle is the cam's profile (lift scaled
 * onto the base circle). A valve is shown open while its flow is above a thousandth of the
 * cycle's peak flow (the regularised valve law leaks a trickle). */
#include "animation.h"

#include <math.h>
#include <string.h>

#include "drive.h"
#include "escape.h"

#define PI 3.14159265358979323846

enum { FRAMES = 240, PROFILE = 180 };

/* The sample state at time t (linear between the samples around it). */
static void state_at(const series_t *s, size_t first, size_t last, double t, series_point_t *out)
{
    size_t lo = first, hi = last;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (s->points[mid].t <= t) lo = mid;
        else hi = mid;
    }
    const series_point_t *a = &s->points[lo], *b = &s->points[hi];
    double w = b->t > a->t ? (t - a->t) / (b->t - a->t) : 0.0;
    if (w < 0.0) w = 0.0;
    if (w > 1.0) w = 1.0;
    *out = *a;
#define MIX(m) out->m = a->m + w * (b->m - a->m)
    MIX(t); MIX(phi); MIX(x); MIX(v); MIX(p_disp); MIX(q_delivery); MIX(q_supply); MIX(omega);
#undef MIX
}

static void js_array(FILE *f, const char *name, const double *v, size_t n, int digits)
{
    fprintf(f, "var %s=[", name);
    for (size_t i = 0; i < n; i++) fprintf(f, "%s%.*g", i ? "," : "", digits, isfinite(v[i]) ? v[i] : 0.0);
    fputs("];\n", f);
}

/* The static drawing: cylinder, pipes, valves, the shaft; the script moves its parts by id. */
static void drawing(FILE *f, int cam, const double *profile_r)
{
    fputs("<svg id=\"mechanism\" class=\"animation\" width=\"560\" height=\"390\" viewBox=\"0 0 560 390\" "
          "font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"12\" data-frame=\"0\" "
          "data-frames-shown=\"0\">\n<title>The mechanism over the last cycle</title>\n"
          "<rect width=\"560\" height=\"390\" fill=\"#ffffff\"/>\n", f);
    /* pipes: tank on the left, consumer on the right */
    fputs("<rect x=\"20\" y=\"30\" width=\"70\" height=\"46\" fill=\"#e8f1fa\" stroke=\"#555\"/>"
          "<text x=\"55\" y=\"90\" text-anchor=\"middle\">tank</text>\n"
          "<rect x=\"390\" y=\"30\" width=\"90\" height=\"46\" fill=\"#f3f3f3\" stroke=\"#555\"/>"
          "<text x=\"435\" y=\"90\" text-anchor=\"middle\">consumer</text>\n"
          "<line x1=\"90\" y1=\"56\" x2=\"190\" y2=\"56\" stroke=\"#555\" stroke-width=\"6\"/>"
          "<line x1=\"290\" y1=\"56\" x2=\"390\" y2=\"56\" stroke=\"#555\" stroke-width=\"6\"/>\n", f);
    /* the dispenser cylinder and its chamber, whose shade follows the pressure */
    fputs("<rect x=\"190\" y=\"30\" width=\"100\" height=\"150\" fill=\"#fafafa\" stroke=\"#333\" stroke-width=\"2\"/>\n"
          "<rect id=\"chamber\" x=\"192\" y=\"32\" width=\"96\" height=\"100\" fill=\"#9ecae1\"/>\n"
          "<g id=\"plunger\"><rect x=\"194\" y=\"0\" width=\"92\" height=\"16\" fill=\"#777\" stroke=\"#333\"/>"
          "<rect x=\"232\" y=\"16\" width=\"16\" height=\"109\" fill=\"#999\" stroke=\"#333\"/></g>\n", f);
    fputs("<circle id=\"valve-supply\" cx=\"160\" cy=\"56\" r=\"11\" fill=\"#bbbbbb\" stroke=\"#333\"/>"
          "<text x=\"160\" y=\"24\" text-anchor=\"middle\">supply valve</text>\n"
          "<circle id=\"valve-delivery\" cx=\"320\" cy=\"56\" r=\"11\" fill=\"#bbbbbb\" stroke=\"#333\"/>"
          "<text x=\"320\" y=\"24\" text-anchor=\"middle\">delivery valve</text>\n", f);
    if (cam) {
        fputs("<g transform=\"translate(240,270)\"><g id=\"shaft\">\n<path d=\"", f);
        for (int i = 0; i < PROFILE; i++) {
            double a = 2.0 * PI * i / PROFILE; /* body angle; screen up is -y */
            fprintf(f, "%s%.1f %.1f", i ? " L" : "M", profile_r[i] * sin(a), -profile_r[i] * cos(a));
        }
        fputs(" Z\" fill=\"#f0c987\" stroke=\"#8a6d2f\" stroke-width=\"1.5\"/>"
              "<circle r=\"5\" fill=\"#333\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"-30\" stroke=\"#8a6d2f\"/></g></g>\n"
              "<text x=\"330\" y=\"300\">cam</text>\n", f);
    } else {
        fputs("<rect x=\"200\" y=\"200\" width=\"80\" height=\"60\" fill=\"#fff4e0\" stroke=\"#333\" stroke-width=\"2\"/>"
              "<text x=\"290\" y=\"250\">power cylinder</text>\n"
              "<g transform=\"translate(90,270)\"><g id=\"shaft\"><circle r=\"34\" fill=\"#f0c987\" stroke=\"#8a6d2f\" "
              "stroke-width=\"1.5\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"-34\" stroke=\"#333\" stroke-width=\"3\"/>"
              "</g></g>\n<text x=\"90\" y=\"325\" text-anchor=\"middle\">pump shaft</text>\n"
              "<line x1=\"124\" y1=\"250\" x2=\"200\" y2=\"250\" stroke=\"#555\" stroke-width=\"5\"/>\n", f);
    }
    fputs("<text id=\"anim-time\" x=\"360\" y=\"140\">t = 0 s</text>\n"
          "<text id=\"anim-x\" x=\"360\" y=\"160\"></text>\n<text id=\"anim-p\" x=\"360\" y=\"180\"></text>\n"
          "</svg>\n", f);
}

static const char script[] =
    "(function(){\n"
    "function init(){\n"
    "var svg=document.getElementById('mechanism');\n"
    "var fig=document.querySelector('#time-histories + figure svg');\n"
    "var cursor=null;\n"
    "if(fig){cursor=document.createElementNS(fig.namespaceURI,'line');\n"
    " cursor.setAttribute('id','time-cursor');cursor.setAttribute('y1',G.y0);cursor.setAttribute('y2',G.y1);\n"
    " cursor.setAttribute('stroke','#CC0000');cursor.setAttribute('stroke-width','1.5');fig.appendChild(cursor);}\n"
    "var plunger=document.getElementById('plunger'),chamber=document.getElementById('chamber');\n"
    "var shaft=document.getElementById('shaft'),vs=document.getElementById('valve-supply');\n"
    "var vd=document.getElementById('valve-delivery'),tt=document.getElementById('anim-time');\n"
    "var tx=document.getElementById('anim-x'),tp=document.getElementById('anim-p');\n"
    "var button=document.getElementById('anim-toggle');\n"
    "var playing=true,start=null,shown=0,paused_at=0;\n"
    "button.addEventListener('click',function(){playing=!playing;button.textContent=playing?'pause':'play';\n"
    " if(playing){start=null;window.requestAnimationFrame(step);}});\n"
    "function show(k){\n"
    " var head=HEAD0-LIFT*X[k]/L;\n"
    " plunger.setAttribute('transform','translate(0,'+head.toFixed(1)+')');\n"
    " chamber.setAttribute('height',Math.max(0,head-32).toFixed(1));\n"
    " var shade=Math.min(1,Math.max(0,P[k]/PMAX));\n"
    " chamber.setAttribute('fill','rgb('+Math.round(222-160*shade)+','+Math.round(235-120*shade)+','+Math.round(247-60*shade)+')');\n"
    " shaft.setAttribute('transform','rotate('+(-PHI[k]*180/Math.PI).toFixed(2)+')');\n"
    " vs.setAttribute('fill',Q2[k]>QOPEN?'#009E73':'#bbbbbb');\n"
    " vd.setAttribute('fill',Q1[k]>QOPEN?'#009E73':'#bbbbbb');\n"
    " tt.textContent='t = '+T[k].toFixed(4)+' s';\n"
    " tx.textContent='x = '+(X[k]*1e3).toFixed(2)+' mm';\n"
    " tp.textContent='p_disp = '+(P[k]*1e-6).toFixed(3)+' MPa';\n"
    " if(cursor){var cx=G.x0+(T[k]-G.t0)/(G.t1-G.t0)*(G.x1-G.x0);cursor.setAttribute('x1',cx.toFixed(1));\n"
    "  cursor.setAttribute('x2',cx.toFixed(1));}\n"
    " svg.setAttribute('data-frame',k);svg.setAttribute('data-frames-shown',++shown);}\n"
    "function step(now){if(!playing)return;if(start===null)start=now-paused_at;\n"
    " paused_at=(now-start)%PERIOD;show(Math.floor(paused_at/PERIOD*T.length)%T.length);\n"
    " window.requestAnimationFrame(step);}\n"
    "show(0);window.requestAnimationFrame(step);}\n"
    "/* the figure with the cursor comes after this script in the page */\n"
    "if(document.readyState==='loading')document.addEventListener('DOMContentLoaded',init);else init();\n"
    "})();\n";

void animation_write(FILE *f, const design_t *d, const run_result_t *r, const plot_t *plot)
{
    if (plot->ntraces == 0 || plot->traces[0].series->count < 2 || r->ncycles == 0) return;
    const series_t *s = plot->traces[0].series;
    const dose_cycle_t *c = &r->cycles[r->ncycles - 1];
    size_t first = 0, last = s->count - 1;
    double t0 = c->t_start, t1 = c->t_start + c->duration;
    if (!(t1 > t0) || t1 > s->points[last].t) t1 = s->points[last].t;
    if (t0 < s->points[0].t) t0 = s->points[0].t;
    double T[FRAMES], X[FRAMES], PHI[FRAMES], P[FRAMES], Q1[FRAMES], Q2[FRAMES];
    double qmax = 0.0, pmax = 0.0;
    for (int k = 0; k < FRAMES; k++) {
        series_point_t p;
        state_at(s, first, last, t0 + (t1 - t0) * k / (FRAMES - 1), &p);
        T[k] = p.t, X[k] = p.x, PHI[k] = p.phi, P[k] = p.p_disp, Q1[k] = p.q_delivery, Q2[k] = p.q_supply;
        qmax = fmax(qmax, fmax(fabs(Q1[k]), fabs(Q2[k])));
        pmax = fmax(pmax, P[k]);
    }
    double stroke = 0.02;
    dose_get(d->model, "plunger.stroke", &stroke);
    int cam = (drive_reports(d->drive) & DOSE_REPORTS_CAM) != 0;
    /* the cam profile: lift against the shaft angle over the cycle, on a 45 px base circle */
    double profile[PROFILE];
    for (int i = 0; i < PROFILE; i++) {
        double want = 2.0 * PI * i / PROFILE, best = 1e300, lift = 0.0;
        for (int k = 0; k < FRAMES; k++) {
            double a = fmod(PHI[k], 2.0 * PI);
            if (a < 0) a += 2.0 * PI;
            double dist = fabs(a - want);
            dist = fmin(dist, 2.0 * PI - dist);
            if (dist < best) best = dist, lift = X[k];
        }
        profile[i] = 45.0 + 60.0 * lift / stroke;
    }
    svg_time_geometry_t g;
    svg_time_geometry(plot, &g);
    fputs("<h2 id=\"mechanism-animation\">The mechanism over the last cycle</h2>\n<figure>\n", f);
    drawing(f, cam, profile);
    fputs("<figcaption>The last cycle at its own pace, repeated: ", f);
    escape_xml(f, cam ? "the cam turns, the follower lifts the plunger" : "the pump turns, the power cylinder drives the plunger");
    fputs("; a valve is green while it is open. The red line on the time histories below is the same instant. "
          "<button id=\"anim-toggle\" type=\"button\">pause</button></figcaption>\n</figure>\n", f);
    fputs("<script>//<![CDATA[\n", f);
    js_array(f, "T", T, FRAMES, 9);
    js_array(f, "X", X, FRAMES, 6);
    js_array(f, "PHI", PHI, FRAMES, 7);
    js_array(f, "P", P, FRAMES, 6);
    js_array(f, "Q1", Q1, FRAMES, 4);
    js_array(f, "Q2", Q2, FRAMES, 4);
    /* the plunger's head: 60 px of travel over the stroke, from y = 100 at x = 0, so that its rod
     * (16 + 109 px) rests on the cam's 45 px base circle centred at y = 270 */
    fprintf(f, "var L=%.9g,LIFT=60,HEAD0=100,PMAX=%.6g,QOPEN=%.4g,PERIOD=%.0f;\n", stroke,
            pmax > 0.0 ? pmax : 1.0, 1e-3 * qmax, fmax(2000.0, fmin(8000.0, 4000.0 * (t1 - t0))));
    fprintf(f, "var G={t0:%.9g,t1:%.9g,x0:%.3f,x1:%.3f,y0:%.1f,y1:%.1f};\n", g.t_lo, g.t_hi, g.x_lo, g.x_hi, g.y_top,
            g.y_bottom);
    fputs(script, f);
    fputs("//]]></script>\n", f);
}
