<PHONEME time="0.5" textgrid="missing-phone-tier.TextGrid"/>
