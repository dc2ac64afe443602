# webgear: two commands on a fresh machine -- `make demo` and `make test`.
PYTHON ?= $(shell command -v python3.11 2>/dev/null || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
PIP    := $(BIN)/python -m pip --disable-pip-version-check -q

.PHONY: install demo test test-slow bench response-model clean

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PIP) install torch==2.13.0    # the CPU wheel on this machine's disk; an unpinned torch pulls a CUDA build
	$(PIP) install -e ".[test]"
	touch $(STAMP)

# `make demo`: nine stages, each announced with what it runs and about how long it takes on 2
# cores (measured on a shared machine: 4 min on a first run, in which numba compiles the dynamics
# kernels once, about a minute; up to 6 min with the machine busy). The PDFs need headless Chromium: without one
# the HTML reports are written and one line says how to get the PDFs.
HAS_BROWSER = $(BIN)/python -c "import sys; from webgear.reports.render import find_chromium; sys.exit(find_chromium() is None)"
NO_BROWSER  = echo "make demo: no headless Chromium here, so $(1) without its PDF; for the PDF: apt-get install chromium (or set WEBGEAR_CHROMIUM to a Chrome or Chromium executable) and run make demo again"

demo: install
	@mkdir -p demo
	@echo "== make demo: the reference design through every model, the seed paper's studies, a design campaign and its report: 4-6 minutes on 2 cores"
	@echo "== 1/9 the reference design, its ring, mesh and bearings (about 15 s)"
	$(BIN)/webgear design show reference
	$(BIN)/webgear ring compare --design reference
	$(BIN)/webgear mesh --design reference --plot demo/mesh.png --force
	$(BIN)/webgear bearing solve --design reference --load-N 2000 --speed-rpm 8000
	$(BIN)/webgear bearing sweep --design reference --load-N 2000 --plot demo/bearing_sweep.png --csv demo/bearing_sweep.csv --force
	$(BIN)/webgear bearing thrust --design reference
	$(BIN)/webgear bearing coefficients --ld 0.5 --eccentricity 0.6 --model bundled
	@echo "== 2/9 the full 26-DOF model at the design point (about 10 s; a minute more on the first run, which compiles the kernels)"
	$(BIN)/webgear simulate --design reference --plot demo/simulate.png --force
	@echo "== 3/9 the seed paper's sweeps, Fig. 10-20 (about 75 s)"
	$(BIN)/webgear sweep --param ring_material --plot demo/fig10_materials.png --csv demo/fig10_materials.csv --force
	$(BIN)/webgear sweep --param ring_material --pinion-axial 1e9 --plot demo/fig10_materials_located.png --csv demo/fig10_materials_located.csv --force
	$(BIN)/webgear sweep --param speed_rpm --from 1000 --to 15000 --points 60 --shared-mesh --plot demo/fig11_12_speed.png --csv demo/fig11_12_speed.csv --force
	$(BIN)/webgear sweep --param power_kW --from 20 --to 1000 --points 12 --log --shared-mesh --plot demo/fig13_14_power.png --csv demo/fig13_14_power.csv --force
	$(BIN)/webgear sweep --param input_fluctuation --from 0 --to 0.3 --points 7 --plot demo/fig15_input_fluctuation.png --csv demo/fig15_input_fluctuation.csv --force
	$(BIN)/webgear sweep --param output_fluctuation --from 0 --to 0.3 --points 7 --plot demo/fig16_output_fluctuation.png --csv demo/fig16_output_fluctuation.csv --force
	$(BIN)/webgear sweep --param pinion_groove_diameter_m --from 0.02 --to 0.045 --points 6 --pinion-axial 1e9 --plot demo/fig17_pinion_groove.png --csv demo/fig17_pinion_groove.csv --force
	$(BIN)/webgear sweep --param gear_groove_diameter_m --from 0.03 --to 0.065 --points 6 --pinion-axial 1e9 --plot demo/fig18_gear_groove.png --csv demo/fig18_gear_groove.csv --force
	$(BIN)/webgear sweep --param pinion_groove_length_m --from 0.005 --to 0.05 --points 6 --pinion-axial 1e9 --plot demo/fig19_groove_length.png --csv demo/fig19_groove_length.csv --force
	$(BIN)/webgear sweep --param web_mass_factor --from 0.01 --to 10 --points 7 --log --plot demo/fig20_web_mass.png --csv demo/fig20_web_mass.csv --force
	@echo "== where the motion is not period-1: the stored motion map (webgear motion-map run --out DIR recomputes it, about 6 min)"
	$(BIN)/webgear motion-map show
	$(BIN)/webgear motion-map plot --plot demo/motion_map.png --force
	@echo "== 4/9 a bearing dataset, 1024 points (about 10 s)"
	$(BIN)/webgear dataset generate datasets/specs/bearing_ocvirk_demo.toml --force
	@echo "== 5/9 the located design: materials, speed and power sweeps (about 35 s)"
	$(BIN)/webgear design show located
	$(BIN)/webgear sweep --design located --param ring_material --plot demo/located_materials.png --csv demo/located_materials.csv --force
	$(BIN)/webgear sweep --design located --param speed_rpm --from 1000 --to 15000 --points 29 --shared-mesh --plot demo/located_speed.png --csv demo/located_speed.csv --force
	$(BIN)/webgear sweep --design located --param power_kW --from 1 --to 1500 --points 12 --log --plot demo/located_power.png --csv demo/located_power.csv --force
	@echo "== 6/9 the shipped response surrogate's predictions (about 15 s)"
	$(BIN)/webgear predict --model bundled --design located
	$(BIN)/webgear predict --model bundled --design located --set ring.thickness_m=0.004 --set gear_pair.errors.timing_error_m=-5e-6
	@echo "== 7/9 a design campaign on the located design: search, verification on the full model (1-2 minutes)"
	rm -rf runs/located
	$(BIN)/webgear campaign run located --out runs/located
	$(BIN)/webgear campaign status runs/located
	$(BIN)/webgear simulate --design runs/located/recommended.toml
	@echo "== 8/9 the campaign's report (15-50 s)"
	@if $(HAS_BROWSER); then \
	  echo "$(BIN)/webgear report campaign runs/located --pdf runs/located/report.pdf --force"; \
	  $(BIN)/webgear report campaign runs/located --pdf runs/located/report.pdf --force; \
	else \
	  echo "$(BIN)/webgear report campaign runs/located --force"; \
	  rm -f runs/located/report.pdf; \
	  $(BIN)/webgear report campaign runs/located --force && $(call NO_BROWSER,runs/located/report.html); \
	fi
	@echo "== 9/9 the seed paper's report from the sweeps above (about 10 s)"
	@if $(HAS_BROWSER); then \
	  echo "$(BIN)/webgear report paper --out demo/paper_report.html --pdf demo/paper_report.pdf --force"; \
	  $(BIN)/webgear report paper --out demo/paper_report.html --pdf demo/paper_report.pdf --force; \
	else \
	  echo "$(BIN)/webgear report paper --out demo/paper_report.html --force"; \
	  rm -f demo/paper_report.pdf; \
	  $(BIN)/webgear report paper --out demo/paper_report.html --force && $(call NO_BROWSER,demo/paper_report.html); \
	fi
	@echo "demo figures and tables are in demo/; the campaign's run folder and report are in runs/located"

test: install
	$(BIN)/python -m pytest -m "not slow" -q

test-slow: install
	$(BIN)/python -m pytest -m slow -q

# the response surrogate's studies need its datasets: `make response-model` runs two of them,
# `benchmarks/response_harmonic.py`, `response_active.py` and `response_distill.py`
# (--train DIR --test DIR) the others
bench: install
	@for b in benchmarks/[!_]*.py; do case $$b in *response_study.py|*surrogate_response.py|*response_harmonic.py|*response_active.py|*response_distill.py) continue;; esac; \
	  echo "== $$b"; PYTHONPATH=. $(BIN)/python $$b || exit 1; done

# the shipped response surrogates, reproducibly: the training and held-out datasets (about 12 min
# on 2 cores; an interrupted run resumes), the study that trains and writes the fast tier, the
# datasets' harmonic balance (about 3 min, resumable) and the harmonic tier
response-model: install
	for d in web_design web_design_holdout; do \
	  $(BIN)/webgear dataset generate datasets/specs/$$d.toml --out datasets/out/$$d \
	    $$(test -d datasets/out/$$d && echo --resume) || exit 1; done
	PYTHONPATH=. $(BIN)/python benchmarks/response_study.py --train datasets/out/web_design \
	  --test datasets/out/web_design_holdout --ship webgear/surrogates/data/response_located.pt
	$(BIN)/webgear dataset harmonic datasets/out/web_design
	$(BIN)/webgear dataset harmonic datasets/out/web_design_holdout
	$(BIN)/webgear train response --harmonic --data datasets/out/web_design --test datasets/out/web_design_holdout \
	  --out webgear/surrogates/data/response_located_harmonic.pt --force

clean:
	rm -rf $(VENV) .pytest_cache build *.egg-info demo
